#pragma once
// Polling with a bounded wait that does not steal the core. Idle participants
// must not spin (2-core machines: a spinning rank slows the one doing the work),
// but short waits must stay short: spin briefly, then yield, then sleep with a
// growing pause up to 1 ms.
#include <chrono>
#include <thread>

namespace pfc::transport {

template <class Ready>
bool wait_until(std::chrono::steady_clock::time_point deadline, Ready ready) {
  using namespace std::chrono;
  const auto start = steady_clock::now();
  auto pause = microseconds(5);
  for (;;) {
    if (ready()) return true;
    const auto now = steady_clock::now();
    if (now >= deadline) return false;
    const auto waited = now - start;
    if (waited < microseconds(50)) continue;              // spin: answers within ~50 us
    if (waited < microseconds(500)) { std::this_thread::yield(); continue; }
    std::this_thread::sleep_for(pause);
    pause = std::min(pause * 2, duration_cast<microseconds>(milliseconds(1)));
  }
}

}  // namespace pfc::transport
