#include "pfc/transport/transport_registry.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pfc/core/user_error.hpp"

namespace pfc::transport {

// Built-in transports, defined in zmq_transport.cpp and mpi_transport.cpp. Listed
// here explicitly: self-registering statics in a static library are dropped by
// the linker when nothing references their object file.
TransportFactory zmq_transport_factory();
TransportFactory mpi_transport_factory();

namespace {
std::vector<TransportFactory>& registry() {
  static std::vector<TransportFactory> factories{zmq_transport_factory(), mpi_transport_factory()};
  return factories;
}
}  // namespace

void register_transport(const TransportFactory& factory) { registry().push_back(factory); }

std::vector<std::string> transport_names() {
  std::vector<std::string> names;
  for (const auto& f : registry()) names.push_back(f.name);
  return names;
}

const TransportFactory& find_transport(const std::string& name) {
  for (const auto& f : registry())
    if (f.name == name) return f;
  throw UserError(
      fmt::format("unknown transport '{}'; known transports: {}", name, fmt::join(transport_names(), ", ")));
}

}  // namespace pfc::transport
