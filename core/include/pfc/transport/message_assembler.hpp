#pragma once
// Puts whole messages together from the frames of several senders at once. A
// participant receives from the coupler and from every peer that produces a
// field it needs; their frames interleave, but each sender's frames arrive in
// order. Each payload chunk goes straight to its place in the receiver's buffer
// (the PayloadSink) and is hashed as it arrives (a large payload on a
// HashWorker thread, overlapping the next chunks' transfer), so the checksum
// is ready soon after the last chunk. A message flagged with a checksum
// trailer (protocols/README.md) completes with the trailer frame after its
// last chunk; the header handed out then carries the trailer's checksum and no
// flag, as if it had come in the header.
//
// Use (a participant): `place()` says where a frame of `bytes` from `source`
// goes; the transport copies (or MPI-receives) it there and calls `arrived()`,
// which is true when that frame completed a message.
// Use (the coupler's hub): `keeping_frames()`; each frame, already in the
// hub's receive buffers, goes to `arrived(source, frame, message)`, which keeps
// it (shared, not copied) as part of the message's payload.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/transport/hash_worker.hpp"
#include "pfc/transport/transport.hpp"

namespace pfc::transport {

class MessageAssembler {
 public:
  // `senders[s]` is the header.sender a message from source s must carry.
  explicit MessageAssembler(std::vector<std::uint16_t> senders);
  // For the coupler's hub: `sources` participants, whose header.sender the
  // coupler checks itself (a hello comes before its participant knows its index).
  static MessageAssembler keeping_frames(std::size_t sources);
  ~MessageAssembler();
  MessageAssembler(MessageAssembler&&) = default;
  MessageAssembler& operator=(MessageAssembler&&);

  std::byte* place(std::size_t source, std::size_t bytes);
  // Throws protocol::DecodeError for a malformed header, a wrong sender, more
  // payload than announced or a checksum mismatch. `sink` is called once per
  // message, when its header is in; its buffer must stay valid until the
  // message is complete (possibly in a later receive()).
  bool arrived(std::size_t source, std::size_t bytes, const PayloadSink& sink, protocol::Header& header);
  // The hub's side: true when `frame` completed a message, then in `message`.
  // Throws protocol::DecodeError as above (but does not check the sender).
  bool arrived(std::size_t source, const Frame& frame, HubMessage& message);

 private:
  struct Partial {
    bool active = false;  // header in, payload (or its trailer) pending
    protocol::Header header;
    std::byte* out = nullptr;
    std::uint64_t offset = 0;
    std::unique_ptr<protocol::PayloadHasher> hasher;  // small payloads: hashed in place
    std::shared_ptr<HashWorker::Job> background;      // large payloads: hashed on worker_
    std::vector<std::byte> head;                      // the header frame, or the trailer (checked in arrived())
    std::vector<Frame> frames;                        // keeping_frames(): the payload's frames so far
  };
  // The header of a message's first frame (`bytes` at `data`), checked.
  protocol::Header first_header(std::size_t source, const std::byte* data, std::size_t bytes) const;
  void start_payload(Partial& p, const protocol::Header& h, std::byte* out);
  void check_chunk(Partial& p, std::size_t bytes);
  void take_chunk(Partial& p, const std::byte* data, std::size_t bytes);
  void take_trailer(Partial& p, const std::byte* data, std::size_t bytes);
  // True when the payload is in and no trailer is announced: the message is complete (checksum verified).
  bool payload_complete(Partial& p);
  std::uint64_t payload_digest(Partial& p);
  void reset(Partial& p);

  std::vector<std::uint16_t> senders_;
  bool check_senders_ = true;
  std::vector<Partial> partial_;
  std::unique_ptr<HashWorker> worker_ = std::make_unique<HashWorker>();  // movable assembler
};

}  // namespace pfc::transport
