#include "pfc/coupler/progress_display.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <string>

namespace pfc::coupler {
namespace {
std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60)
                   : fmt::format("{}:{:02}", s / 60, s % 60);
}

// A wait shorter than this is an ordinary exchange, not worth a word.
constexpr double kNotableWait = 5;
// Off a terminal: a line every 10% of the windows or 10 s, and while waiting every 60 s.
constexpr double kLogInterval = 10;
constexpr double kLogWaitInterval = 60;
}  // namespace

ProgressDisplay::ProgressDisplay(std::FILE* out, bool enabled)
    : ProgressDisplay(out, enabled, ::isatty(::fileno(out)) != 0) {}

ProgressDisplay::ProgressDisplay(std::FILE* out, bool enabled, bool terminal)
    : out_(out), enabled_(enabled), tty_(terminal) {}

std::string ProgressDisplay::line(const Progress& p) const {
  const double fraction = p.windows_total ? double(p.windows_done) / double(p.windows_total) : 1.0;
  constexpr int kBar = 24;
  const int filled = static_cast<int>(fraction * kBar);
  const std::string bar = std::string(filled, '#') + std::string(kBar - filled, '.');
  const double waited = p.wall_seconds - p.waiting_since;
  std::string text = fmt::format("[{}] {:5.1f}%  window {}/{}  ", bar, 100 * fraction, p.windows_done, p.windows_total);

  if (p.windows_done == 0) {
    // Nothing has run yet: say who holds the run up, give no estimate.
    if (!p.waiting)
      text += "starting";
    else if (p.waiting_for.empty())
      text += fmt::format("connecting: waiting {} for every participant to connect", clock_text(waited));
    else
      text += fmt::format("preparing: waiting {} for '{}' (its setup and first window; time left once windows run)",
                          clock_text(waited), p.waiting_for);
    return text + fmt::format("  elapsed {}", clock_text(p.wall_seconds));
  }

  text += fmt::format("t = {:.4g} / {:.4g} s  ", p.time, p.end_time);
  const double span = p.wall_seconds - first_wall_;
  const std::uint64_t windows = p.windows_done - first_windows_;
  if (have_first_window_ && windows > 0 && span > 0) {
    const double rate = double(windows) / span;
    const double bytes = double(p.bytes_exchanged - first_bytes_);
    text += fmt::format("{:.1f} windows/s  {:.1f} MB/s  elapsed {}  left {}", rate, bytes / span / 1e6,
                        clock_text(p.wall_seconds), clock_text(double(p.windows_total - p.windows_done) / rate));
  } else {
    text +=
        fmt::format("elapsed {}  left: estimated from window {} on", clock_text(p.wall_seconds), first_windows_ + 1);
  }
  if (p.waiting && !p.waiting_for.empty() && waited >= kNotableWait)
    text += fmt::format("  waiting {} for '{}'", clock_text(waited), p.waiting_for);
  return text;
}

void ProgressDisplay::update(const Progress& p) {
  if (!enabled_) return;
  if (!have_first_window_ && p.windows_done > 0) {
    // The first window's time includes every participant's preparation: rates start after it.
    have_first_window_ = true;
    first_windows_ = p.windows_done;
    first_wall_ = p.wall_seconds;
    first_bytes_ = p.bytes_exchanged;
  }
  const double fraction = p.windows_total ? double(p.windows_done) / double(p.windows_total) : 1.0;
  const bool last = p.windows_done == p.windows_total && !p.waiting;
  const int decile = static_cast<int>(fraction * 10);
  const double since_draw = p.wall_seconds - last_draw_;
  if (tty_) {
    if (!last && last_draw_ >= 0 && since_draw < 0.1) return;
  } else if (!last && last_draw_ >= 0) {
    const bool new_decile = !p.waiting && decile != last_decile_;
    if (!new_decile && since_draw < (p.waiting ? kLogWaitInterval : kLogInterval)) return;
  }
  last_draw_ = p.wall_seconds;
  if (!p.waiting) last_decile_ = decile;
  const std::string text = line(p);
  if (tty_) {
    std::fprintf(out_, "\r%s\x1b[K", text.c_str());
    drawn_ = true;
  } else {
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
}

void ProgressDisplay::finish() {
  if (enabled_ && tty_ && drawn_) std::fprintf(out_, "\n");
  drawn_ = false;
}

}  // namespace pfc::coupler
