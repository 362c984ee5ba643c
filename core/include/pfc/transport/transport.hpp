#pragma once
// The two ends of a transport. The coupler holds a HubTransport with one
// connection per participant; each participant holds a ClientTransport to the
// coupler and direct data paths to its peers (the participants it sends fields
// to or receives fields from; docs/architecture.md). Messages are header frame +
// payload chunk frames, in order, per connection. Implementations are selected
// by name (transport_registry.hpp).
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/header.hpp"
#include "pfc/transport/frame.hpp"

namespace pfc::transport {

using Milliseconds = std::chrono::milliseconds;

// A whole message as the coupler's hub hands it out: the header, checked
// (with a checksum trailer already taken into it), and the payload as the
// frames it arrived in, shared rather than copied (the trace keeps them).
// The header's sender is not checked here: the coupler does, because a hello
// comes before its participant knows its own index.
struct HubMessage {
  protocol::Header header;
  std::vector<Frame> payload;                    // header.payload_bytes in all, in order
  std::vector<std::byte> payload_bytes() const;  // in one piece (small control payloads)
};

// A participant sent frames that do not make a message of the protocol
// (header, sizes, checksum trailer, checksum): `participant` names it.
class MalformedMessage : public protocol::DecodeError {
 public:
  MalformedMessage(int participant, const std::string& what) : protocol::DecodeError(what), participant_(participant) {}
  int participant() const { return participant_; }

 private:
  int participant_;
};

class HubTransport {
 public:
  virtual ~HubTransport() = default;
  // Where clients connect, e.g. "ipc:///tmp/pfc-1234/coupler.ipc" (given to them as PFC_ENDPOINT).
  virtual std::string endpoint() const = 0;
  // Queues one message (header + header.payload_bytes of payload, whose
  // checksum the header carries) for a participant (index in the case file);
  // never blocks for long. The transport frames it.
  virtual void send(int participant, const protocol::Header& header, const void* payload) = 0;
  // Waits at most `timeout` for the next whole message from any participant.
  // Returns false on timeout; otherwise sets `participant` and `message`.
  // Throws MalformedMessage when a participant's frames are not a message.
  virtual bool receive(Milliseconds timeout, int& participant, HubMessage& message) = 0;
  // Waits at most `timeout` until every queued message has left this process.
  virtual void flush(Milliseconds timeout) = 0;
  // The run failed and the participants have been told: the transport bounds
  // the job's end (MPI: MPI_Finalize waits for every program of the job, and a
  // participant stuck in its solver never gets there).
  virtual void run_failed() {}
  // Messages for a participant that was not connected (not yet, or no longer),
  // dropped rather than queued (ZeroMQ); other transports never drop.
  virtual std::uint64_t messages_dropped() const { return 0; }
};

// Where a received payload goes: given the (validated) header, returns a buffer of
// header.payload_bytes bytes. Lets participants reuse their own arrays. Messages
// of several senders may be under way at once: the buffer must stay valid until
// that message is returned, which may be by a later receive().
using PayloadSink = std::function<std::byte*(const protocol::Header&)>;

struct PeerAddress {
  std::string name;
  std::string endpoint;  // its data_endpoint()
};

class ClientTransport {
 public:
  virtual ~ClientTransport() = default;
  // Sends header + payload (payload_bytes from the header), chunked, to the coupler.
  // Returns when the caller may reuse `payload`.
  virtual void send(const protocol::Header& header, const void* payload) = 0;

  // Where peers reach this participant, told to the coupler in hello ("" when the
  // transport needs no address, as MPI).
  virtual std::string data_endpoint() const = 0;
  // From the coupler's welcome: this participant's index and every participant's
  // name and data endpoint, by index. Called once, before send_data().
  virtual void connect_peers(std::uint16_t self, const std::vector<PeerAddress>& peers) = 0;
  // Sends a data message straight to each participant in `consumers` (the header's
  // receiver set to each) and, when `copy_to_coupler`, the same bytes to the
  // coupler for its trace (receiver = coupler). The transport computes the
  // payload checksum (the header's payload_checksum is ignored): in the header
  // for a payload in the header's frame, in a checksum trailer after chunks, so
  // that the hashing overlaps the transfer. Returns when the caller may reuse
  // `payload`.
  virtual void send_data(const protocol::Header& header, const void* payload, const std::vector<int>& consumers,
                         bool copy_to_coupler) = 0;

  // Waits at most `timeout` for the next whole message from the coupler or any
  // peer (header.sender says which); validates the header and the payload
  // checksum (throws protocol::DecodeError). Returns false on timeout.
  virtual bool receive(Milliseconds timeout, protocol::Header& header, const PayloadSink& sink) = 0;
};

}  // namespace pfc::transport
