#pragma once
// Transports selected by name from the case file (transport.type), as
// OpenFOAM's run-time selection does. Built-ins: "zmq", "mpi".
#include <memory>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/transport/transport.hpp"

namespace pfc::transport {

struct HubOptions {
  TransportConfig config;
  std::vector<std::string> participants;  // index -> name
  std::string run_directory;              // for ipc sockets
  // The coupler traces: the participants' copies must not wait for it, so it
  // polls actively (MPI); without a trace it polls lazily and leaves the cores
  // to the participants.
  bool trace = false;
  std::string case_file;  // named in errors the transport itself reports (MPI start-up)
};

// Environment variables `pfc run` sets for the programs of an MPMD job (the
// bounds on its start and end: core/transport/mpi_job_watch.hpp).
inline constexpr const char* kMpiStartedDirVariable = "PFC_MPI_STARTED_DIR";        // folder of start markers
inline constexpr const char* kMpiCouplerFailedVariable = "PFC_MPI_COUPLER_FAILED";  // created when the run failed

struct ClientOptions {
  std::string participant;  // name
  std::string endpoint;     // from the hub (PFC_ENDPOINT); unused by mpi
};

struct TransportFactory {
  std::string name;
  std::string description;
  std::unique_ptr<HubTransport> (*make_hub)(const HubOptions&);
  std::unique_ptr<ClientTransport> (*make_client)(const ClientOptions&);
};

// Throws pfc::UserError listing the known names when `name` is unknown.
const TransportFactory& find_transport(const std::string& name);
std::vector<std::string> transport_names();
void register_transport(const TransportFactory& factory);  // for transports outside the core

}  // namespace pfc::transport
