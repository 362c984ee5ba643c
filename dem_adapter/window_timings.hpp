#pragma once
// Where pfc-liggghts spends the wall time of each coupling window, one CSV row
// per window (the file of --timings, default pfc-liggghts-timings.csv in the
// working directory; columns in docs/dem-adapter.md). Variants of one case that share
// the DEM's folder give each run its own name with --timings (cases/fluidized_bed's
// case_long.yaml: pfc-liggghts-timings_long.csv). benchmarks/bench_fluidized_bed
// reads it next to the fluid's monitors.csv to split a run's wall time.
//
// The clock columns are std::chrono::steady_clock (CLOCK_MONOTONIC on Linux),
// which all processes of one machine share: the rows of the DEM and of the fluid
// can be laid on one time line.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

namespace pfc::dem {

struct WindowTimings {
  std::uint64_t window = 0;
  double time = 0;            // window start [s]
  std::size_t particles = 0;  // rows of the particle_state sent
  long long dem_steps = 0;
  std::chrono::steady_clock::time_point started, finished;  // next_window() returned / finish_window() returned
  double seconds_liggghts = 0;                              // in LIGGGHTS `run` commands
  double seconds_adapter = 0;      // ours: applying forces, gathering, packing and checking particle data
  double seconds_client_wait = 0;  // in the next_window() that started this window (the others at work + exchange)
  double seconds_client_send = 0;  // write(), heartbeat(), finish_window()
};

class WindowTimingsFile {
 public:
  // An empty path writes nothing. Throws pfc::UserError naming the path when it cannot be written.
  explicit WindowTimingsFile(const std::string& path);
  ~WindowTimingsFile();
  WindowTimingsFile(const WindowTimingsFile&) = delete;
  WindowTimingsFile& operator=(const WindowTimingsFile&) = delete;

  void write(const WindowTimings& t);

 private:
  std::FILE* file_ = nullptr;
};

}  // namespace pfc::dem
