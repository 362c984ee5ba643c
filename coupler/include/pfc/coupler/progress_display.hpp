#pragma once
// What a person sees while a run goes on: simulated time, windows per second,
// time left. On a terminal one line is redrawn (at most 10 times a second);
// otherwise (logs, CI, mpirun) a line is printed every 10% or 10 s.
#include <cstdio>

#include "pfc/coupler/coupler.hpp"

namespace pfc::coupler {

class ProgressDisplay {
 public:
  explicit ProgressDisplay(std::FILE* out, bool enabled = true);
  void update(const Progress& p);
  void finish();  // ends the redrawn line

 private:
  std::FILE* out_;
  bool enabled_;
  bool tty_;
  double last_draw_ = -1;
  int last_decile_ = -1;
  bool drawn_ = false;
};

}  // namespace pfc::coupler
