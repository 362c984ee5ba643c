#pragma once
// `pfc run CASE`: runs the setup commands, then asks the case's transport to
// start the coupler and the participants (pfc/transport/launch.hpp), shows
// progress, prints a summary. `pfc serve CASE`: the coupler alone, as one
// program of a job that the transport's launch started.
#include <string>

#include "pfc/core/case_config.hpp"

namespace pfc::coupler {

struct RunOptions {
  bool progress = true;
  std::string pfc_executable;  // this program, for a launch that starts the coupler as `pfc serve CASE`
};

// Returns the process exit code: 0 when every participant finished the run.
int run_case(const CaseConfig& config, const RunOptions& options);

// The coupler side of a run whose launch started it as a program of its own (`pfc serve CASE`).
int serve_case(const CaseConfig& config, const RunOptions& options);

// Where a run writes its logs: <case dir>/run/logs/<participant>.log
std::string run_directory(const CaseConfig& config);

}  // namespace pfc::coupler
