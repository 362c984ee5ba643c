#pragma once
// Puts whole messages together from the frames of several senders at once. A
// participant receives from the coupler and from every peer that produces a
// field it needs; their frames interleave, but each sender's frames arrive in
// order. Each payload chunk goes straight to its place in the receiver's buffer
// (the PayloadSink) and is hashed as it arrives, so the checksum is ready when
// the last chunk is.
//
// Use: `place()` says where a frame of `bytes` from `source` goes; the
// transport copies (or MPI-receives) it there and calls `arrived()`, which is
// true when that frame completed a message.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/transport/transport.hpp"

namespace pfc::transport {

class MessageAssembler {
 public:
  // `senders[s]` is the header.sender a message from source s must carry.
  explicit MessageAssembler(std::vector<std::uint16_t> senders);

  std::byte* place(std::size_t source, std::size_t bytes);
  // Throws protocol::DecodeError for a malformed header, a wrong sender, more
  // payload than announced or a checksum mismatch. `sink` is called once per
  // message, when its header is in; its buffer must stay valid until the
  // message is complete (possibly in a later receive()).
  bool arrived(std::size_t source, std::size_t bytes, const PayloadSink& sink, protocol::Header& header);

 private:
  struct Partial {
    bool active = false;  // header in, payload pending
    protocol::Header header;
    std::byte* out = nullptr;
    std::uint64_t offset = 0;
    std::unique_ptr<protocol::PayloadHasher> hasher;
    std::vector<std::byte> head;  // the header frame (any size, checked in arrived())
  };
  std::vector<std::uint16_t> senders_;
  std::vector<Partial> partial_;
};

}  // namespace pfc::transport
