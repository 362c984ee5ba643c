#pragma once
// What a person sees while a run goes on: simulated time, windows per second,
// time left. On a terminal one line is redrawn (at most 10 times a second);
// otherwise (logs, CI, mpirun) a line is printed every 10% or 10 s, and while
// the coupler waits every 60 s.
//
// Before the first window completes, participants are still preparing (a DEM
// settling its bed can take many minutes): the display then says whom the
// coupler waits for and since when, not a time left. The rate, and the time
// left, come only from windows that complete after the first one, so the
// preparation is not mistaken for slow windows.
#include <cstdint>
#include <cstdio>
#include <string>

namespace pfc::coupler {

// The coupler's state, reported after every window and while it waits.
struct Progress {
  std::uint64_t windows_done = 0;
  std::uint64_t windows_total = 0;
  double time = 0;          // simulated [s]
  double end_time = 0;      // [s]
  double wall_seconds = 0;  // since the coupler started
  std::uint64_t bytes_exchanged = 0;
  // While the coupler waits: the participant it waits for ("" while it waits for
  // every participant to connect) and the wall_seconds at which that wait began.
  bool waiting = false;
  std::string waiting_for;
  double waiting_since = 0;
};

class ProgressDisplay {
 public:
  // `out` a terminal: one redrawn line; anything else: one line per report.
  explicit ProgressDisplay(std::FILE* out, bool enabled = true);
  ProgressDisplay(std::FILE* out, bool enabled, bool terminal);
  void update(const Progress& p);
  void finish();  // ends the redrawn line

  // The text of the line for `p`, given what the display has seen before.
  std::string line(const Progress& p) const;

 private:
  std::FILE* out_;
  bool enabled_;
  bool tty_;
  double last_draw_ = -1;
  int last_decile_ = -1;
  bool drawn_ = false;
  // The first report after a window had completed: the rate is measured from there.
  bool have_first_window_ = false;
  std::uint64_t first_windows_ = 0;
  double first_wall_ = 0;
  std::uint64_t first_bytes_ = 0;
};

}  // namespace pfc::coupler
