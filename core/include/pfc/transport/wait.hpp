#pragma once
// Polling with a bounded wait that does not steal the core. Idle processes
// must not spin for long (2-core machines: a spinning rank slows the one doing
// the work), but short waits must stay short. A Backoff spins first (answers
// within microseconds), then yields (answers within a scheduler slice), then
// sleeps with a growing pause up to 1 ms. It restarts from spinning whenever the
// caller made progress, so a message arriving in many chunks is received at
// spinning speed, not one chunk per sleep.
#include <algorithm>
#include <chrono>
#include <thread>

namespace pfc::transport {

struct WaitPolicy {
  std::chrono::microseconds spin{50};        // busy polling after the last progress
  std::chrono::microseconds yield{5000};     // then sched_yield until this long after it
  std::chrono::microseconds first_pause{5};  // then sleeps, doubling from this up to max_pause
  std::chrono::microseconds max_pause{1000};
};
// The coupler is off the data path: it looks for messages every 0.5-1 ms, so
// that it does not take CPU time from the participants exchanging data (on two
// cores every wake-up of a third process delays one of them).
inline constexpr WaitPolicy kLazyWait{std::chrono::microseconds(0), std::chrono::microseconds(0),
                                      std::chrono::microseconds(500)};
// A sender whose large payload the receiver is copying (MPI shared memory: the
// receiver does the copy) has nothing to do but notice the chunks complete.
// It sleeps in short pauses so that its core is free for the receiver's hash
// worker: spinning there put the hash in series with the copy.
inline constexpr WaitPolicy kCopiedByReceiverWait{std::chrono::microseconds(0), std::chrono::microseconds(0),
                                                  std::chrono::microseconds(50), std::chrono::microseconds(200)};

class Backoff {
 public:
  explicit Backoff(WaitPolicy policy = {}) : policy_(policy) { progressed(); }
  void progressed() {
    since_ = std::chrono::steady_clock::now();
    pause_ = policy_.first_pause;
  }
  // Called when a poll found nothing.
  void idle() {
    const auto waited = std::chrono::steady_clock::now() - since_;
    if (waited < policy_.spin) return;
    if (waited < policy_.yield) {
      std::this_thread::yield();
      return;
    }
    std::this_thread::sleep_for(pause_);
    pause_ = std::min(pause_ * 2, policy_.max_pause);
  }

 private:
  WaitPolicy policy_;
  std::chrono::steady_clock::time_point since_;
  std::chrono::microseconds pause_;
};

template <class Ready>
bool wait_until(std::chrono::steady_clock::time_point deadline, Ready ready, WaitPolicy policy = {}) {
  Backoff backoff(policy);
  for (;;) {
    if (ready()) return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    backoff.idle();
  }
}

}  // namespace pfc::transport
