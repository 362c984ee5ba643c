#pragma once
// How `pfc run` starts a run: it asks the selected transport
// (TransportFactory::launch, transport_registry.hpp), which knows how its
// programs find each other. ZeroMQ: the coupler in this process, the
// participants its child processes. MPI: one MPMD `mpirun` job whose first
// application is `pfc serve CASE` (the coupler) and the others the
// participants, while this process waits for mpirun.
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/transport/transport.hpp"

namespace pfc::transport {

using Environment = std::vector<std::pair<std::string, std::string>>;
// Has participant i's process ended? How ("(pid 12) exited with code 3"), once
// known; nothing while it runs.
using ProcessWatch = std::function<std::optional<std::string>(int participant)>;

struct LaunchRequest {
  const CaseConfig& config;
  std::string run_directory;   // <case dir>/run, with the logs in logs/
  std::string pfc_executable;  // this program, for a job that starts the coupler as `pfc serve CASE`
  bool progress = true;        // the coupler's progress display (`pfc serve --no-progress` when false)
  // For every program of the run: PFC_TRANSPORT, PFC_CASE, PFC_TIMEOUT. A
  // participant gets PFC_PARTICIPANT (its name) too, PFC_ENDPOINT when the
  // transport has one, and last its own env from the case file.
  Environment environment;
  std::function<std::string(const std::string& participant)> log_file;  // its stdout and stderr
  // Runs the coupler in this process on `hub` (`watch`: the participants'
  // processes, if this process started them); prints the run's summary or its
  // failure. True when the run succeeded.
  std::function<bool(HubTransport& hub, const ProcessWatch& watch)> run_coupler;
};

}  // namespace pfc::transport
