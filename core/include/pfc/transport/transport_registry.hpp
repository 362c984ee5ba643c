#pragma once
// Transports selected by name from the case file (transport.type), as
// OpenFOAM's run-time selection does. Built-ins: "zmq", "mpi". A transport is
// its own set of files in core/transport/ (its hub and client, its launch, the
// reading of its keys) and one line in transport_registry.cpp: nothing else in
// pfc names it.
#include <memory>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/transport/launch.hpp"
#include "pfc/transport/transport.hpp"
#include "pfc/transport/transport_section.hpp"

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

struct ClientOptions {
  std::string participant;  // name
  std::string endpoint;     // from the hub (PFC_ENDPOINT); unused by mpi
};

struct TransportFactory {
  std::string name;
  std::string description;
  std::unique_ptr<HubTransport> (*make_hub)(const HubOptions&);
  std::unique_ptr<ClientTransport> (*make_client)(const ClientOptions&);
  // Its own keys in the case file's transport mapping, read and checked by
  // read_settings (transport_section.hpp) when the case file is loaded.
  std::vector<std::string> keys;
  std::shared_ptr<const TransportSettings> (*read_settings)(TransportSection&);
  // Starts a run for `pfc run` (launch.hpp); returns the exit code.
  int (*launch)(const LaunchRequest&);
};

// Throws pfc::UserError listing the known names when `name` is unknown.
const TransportFactory& find_transport(const std::string& name);
std::vector<std::string> transport_names();
void register_transport(const TransportFactory& factory);  // for transports outside the core

}  // namespace pfc::transport
