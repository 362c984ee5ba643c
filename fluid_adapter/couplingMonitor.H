#pragma once
// Per-window monitors of the fluid adapter, as CSV for plots and checks:
// postProcessing/pfc/monitors.csv (time, particles, outside, volumes, pressure
// drop, drag sums, Newton's-third-law error, pressure residual, timings).
#include <cstdio>
#include <string>

#include "particleCoupling.H"

namespace pfc::fluid {

class CouplingMonitor {
 public:
  explicit CouplingMonitor(const std::string& path);
  ~CouplingMonitor();
  void write(double time, unsigned long window, const CouplingReport& r, double pressure_drop,
             double pressure_residual, double seconds_fluid);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace pfc::fluid
