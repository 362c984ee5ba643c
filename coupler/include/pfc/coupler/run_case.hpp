#pragma once
// `pfc run CASE`: starts the coupler and the participants, shows progress,
// prints a summary. ZeroMQ: the coupler runs in this process and the
// participants are its children. MPI: one MPMD `mpirun` job whose first
// application is `pfc serve CASE` (the coupler) and the others the participants.
#include <string>

#include "pfc/core/case_config.hpp"

namespace pfc::coupler {

struct RunOptions {
  bool progress = true;
  std::string pfc_executable;  // this program, for `pfc serve` under mpirun
};

// Returns the process exit code: 0 when every participant finished the run.
int run_case(const CaseConfig& config, const RunOptions& options);

// The coupler side of an MPI run (`pfc serve CASE`, started by run_case under mpirun).
int serve_case(const CaseConfig& config, const RunOptions& options);

// Where a run writes its logs: <case dir>/run/logs/<participant>.log
std::string run_directory(const CaseConfig& config);

}  // namespace pfc::coupler
