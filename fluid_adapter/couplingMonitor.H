#pragma once
// Per-window monitors of the fluid adapter, as CSV for plots and checks:
// postProcessing/pfc/monitors.csv (time, particles, outside, near the boundary,
// volumes, pressure drop, drag sums, Newton's-third-law error, pressure residual,
// timings, continuity error, mesh quality, the body's pose, gap and traction).
// The columns are read by name (tests, check scripts, benchmarks): new ones go at
// the end, or next to the count they qualify. Some tests match the start of a
// row: time, window, particles, outside stay the first four.
#include <chrono>
#include <cstdio>
#include <string>

#include "bodyCoupling.H"
#include "meshQuality.H"
#include "particleCoupling.H"

namespace pfc::fluid {

// Where the wall time of one window went, for benchmarks/bench_fluidized_bed. The
// clock readings are std::chrono::steady_clock (CLOCK_MONOTONIC on Linux), shared
// by all processes of one machine, so the fluid's windows and the DEM's
// (pfc-liggghts' timings file) lie on one time line.
struct WindowTimings {
  double seconds_openfoam = 0;         // PIMPLE loop (UEqn, pEqn), time step, writing time folders
  double seconds_coupling_models = 0;  // particle location, void fraction, drag, forces, checks, pressure drop
  double seconds_client_wait = 0;      // in the next_window() that started this window (the others at work + exchange)
  double seconds_client_send = 0;      // write(), heartbeat(), finish_window()
  double seconds_body = 0;             // mesh motion, mesh quality, body traction
  std::chrono::steady_clock::time_point started, finished;  // next_window() returned / finish_window() returned
};

// How well a window's fluid steps were solved, beyond the linear solvers' own
// checks: the largest Courant number (interstitial velocity relative to the
// moving mesh) over the window's steps, and the largest initial residual of the
// last PISO corrector's first pressure solve. Where that residual stays near
// the first corrector's, the correctors are not converging the step (a
// Courant number far above 1 in some cells is the usual cause).
struct SolutionReport {
  double max_courant = 0;
  double corrector_residual = 0;
  int correctors = 0;  // the most PISO correctors a step took (extraCorrectors.H)
};

class CouplingMonitor {
 public:
  explicit CouplingMonitor(const std::string& path);
  ~CouplingMonitor();
  void write(double time, unsigned long window, const CouplingReport& r, double pressure_drop,
             double pressure_residual, double seconds_fluid, const WindowTimings& timings, double continuity_error,
             const MeshQualityReport& mesh_quality, const BodyReport& body, const SolutionReport& solution);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace pfc::fluid
