#pragma once
// The two ends of a transport. The coupler holds a HubTransport with one
// connection per participant; each participant holds a ClientTransport to the
// coupler. Messages are header frame + payload chunk frames, in order, per
// connection. Implementations are selected by name (transport_registry.hpp).
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "pfc/protocol/header.hpp"
#include "pfc/transport/frame.hpp"

namespace pfc::transport {

using Milliseconds = std::chrono::milliseconds;

class HubTransport {
 public:
  virtual ~HubTransport() = default;
  // Where clients connect, e.g. "ipc:///tmp/pfc-1234/coupler.ipc" (given to them as PFC_ENDPOINT).
  virtual std::string endpoint() const = 0;
  // Queues one frame for a participant (index in the case file); never blocks for long.
  virtual void send(int participant, const Frame& frame) = 0;
  // Waits at most `timeout` for the next frame from any participant.
  // Returns false on timeout; otherwise sets `participant` and `frame`.
  virtual bool receive(Milliseconds timeout, int& participant, Frame& frame) = 0;
  // Waits at most `timeout` until every queued frame has left this process.
  virtual void flush(Milliseconds timeout) = 0;
};

// Where a received payload goes: given the (validated) header, returns a buffer of
// header.payload_bytes bytes. Lets participants reuse their own arrays.
using PayloadSink = std::function<std::byte*(const protocol::Header&)>;

class ClientTransport {
 public:
  virtual ~ClientTransport() = default;
  // Sends header + payload (payload_bytes from the header), chunked. Returns when the
  // caller may reuse `payload`.
  virtual void send(const protocol::Header& header, const void* payload) = 0;
  // Waits at most `timeout` for the next whole message; validates the header and the
  // payload checksum (throws protocol::DecodeError). Returns false on timeout.
  virtual bool receive(Milliseconds timeout, protocol::Header& header, const PayloadSink& sink) = 0;
};

}  // namespace pfc::transport
