#pragma once
// The ZeroMQ transport's keys in the case file (docs/case-file.md, "transport").
#include <string>

#include "pfc/transport/transport_section.hpp"

namespace pfc::transport {

struct ZmqSettings final : TransportSettings {
  std::string protocol = "ipc";        // zmq_protocol: "ipc" (one host) | "tcp" (several hosts)
  std::string tcp_host = "127.0.0.1";  // tcp_host: where the coupler listens with tcp
  int tcp_port = 0;                    // tcp_port: 0 picks a free port
};

}  // namespace pfc::transport
