#include "pfc/transport/message_assembler.hpp"

#include <fmt/format.h>

#include <cstring>

#include "pfc/core/assert.hpp"

namespace pfc::transport {

MessageAssembler::MessageAssembler(std::vector<std::uint16_t> senders)
    : senders_(std::move(senders)), partial_(senders_.size()) {}

std::byte* MessageAssembler::place(std::size_t source, std::size_t bytes) {
  PFC_ASSERT(source < partial_.size(), "frame from source {} of {}", source, partial_.size());
  Partial& p = partial_[source];
  if (!p.active) {
    p.head.resize(std::max<std::size_t>(bytes, 1));
    return p.head.data();
  }
  if (bytes > p.header.payload_bytes - p.offset)
    throw protocol::DecodeError(fmt::format("payload chunks of a {} message longer than its header announced ({} bytes)",
                                            protocol::to_string(p.header.kind), p.header.payload_bytes));
  return p.out + p.offset;
}

bool MessageAssembler::arrived(std::size_t source, std::size_t bytes, const PayloadSink& sink,
                               protocol::Header& header) {
  Partial& p = partial_[source];
  if (!p.active) {
    if (bytes < protocol::kHeaderSize)
      throw protocol::DecodeError(fmt::format("header frame of {} bytes, expected at least {}", bytes,
                                              protocol::kHeaderSize));
    const protocol::Header h = protocol::decode_header(p.head.data(), protocol::kHeaderSize);
    if (h.sender != senders_[source])
      throw protocol::DecodeError(fmt::format("a {} message from participant {} claims to come from {}",
                                              protocol::to_string(h.kind), senders_[source], h.sender));
    if (bytes > protocol::kHeaderSize) {  // header and payload in one frame
      const std::size_t inline_bytes = bytes - protocol::kHeaderSize;
      if (inline_bytes != h.payload_bytes)
        throw protocol::DecodeError(fmt::format("a {} frame carries {} payload bytes, its header announced {}",
                                                protocol::to_string(h.kind), inline_bytes, h.payload_bytes));
      std::byte* out = sink(h);
      std::memcpy(out, p.head.data() + protocol::kHeaderSize, inline_bytes);
      protocol::verify_payload_checksum(h, protocol::checksum(out, inline_bytes));
      header = h;
      return true;
    }
    if (h.payload_bytes == 0) {
      header = h;
      return true;
    }
    p.header = h;
    p.out = sink(h);
    p.offset = 0;
    p.hasher = std::make_unique<protocol::PayloadHasher>();
    p.active = true;
    return false;
  }
  p.hasher->update(p.out + p.offset, bytes);
  p.offset += bytes;
  if (p.offset < p.header.payload_bytes) return false;
  p.active = false;
  protocol::verify_payload_checksum(p.header, p.hasher->digest());
  header = p.header;
  return true;
}

}  // namespace pfc::transport
