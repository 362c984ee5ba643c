#include "pfc/coupler/progress_display.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <string>

namespace pfc::coupler {
namespace {
std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60) : fmt::format("{}:{:02}", s / 60, s % 60);
}
}  // namespace

ProgressDisplay::ProgressDisplay(std::FILE* out, bool enabled)
    : out_(out), enabled_(enabled), tty_(::isatty(::fileno(out)) != 0) {}

void ProgressDisplay::update(const Progress& p) {
  if (!enabled_) return;
  const double fraction = p.windows_total ? double(p.windows_done) / double(p.windows_total) : 1.0;
  const bool last = p.windows_done == p.windows_total;
  const int decile = static_cast<int>(fraction * 10);
  if (tty_) {
    if (!last && p.wall_seconds - last_draw_ < 0.1) return;
  } else if (!last && decile == last_decile_ && p.wall_seconds - last_draw_ < 10) {
    return;
  }
  last_draw_ = p.wall_seconds;
  last_decile_ = decile;
  const double rate = p.wall_seconds > 0 ? double(p.windows_done) / p.wall_seconds : 0;
  const double left = rate > 0 ? double(p.windows_total - p.windows_done) / rate : 0;
  constexpr int kBar = 24;
  const int filled = static_cast<int>(fraction * kBar);
  const std::string bar = std::string(filled, '#') + std::string(kBar - filled, '.');
  const std::string line = fmt::format(
      "[{}] {:5.1f}%  t = {:.4g} / {:.4g} s  window {}/{}  {:.1f} windows/s  {:.1f} MB/s  elapsed {}  left {}", bar,
      100 * fraction, p.time, p.end_time, p.windows_done, p.windows_total, rate,
      p.wall_seconds > 0 ? double(p.bytes_forwarded) / p.wall_seconds / 1e6 : 0.0, clock_text(p.wall_seconds),
      clock_text(left));
  if (tty_) {
    std::fprintf(out_, "\r%s\x1b[K", line.c_str());
    drawn_ = true;
  } else {
    std::fprintf(out_, "%s\n", line.c_str());
  }
  std::fflush(out_);
}

void ProgressDisplay::finish() {
  if (enabled_ && tty_ && drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
}

}  // namespace pfc::coupler
