#include "pfc/transport/message_assembler.hpp"

#include <fmt/format.h>

#include <cstring>

#include "pfc/core/assert.hpp"

namespace pfc::transport {

MessageAssembler::MessageAssembler(std::vector<std::uint16_t> senders)
    : senders_(std::move(senders)), partial_(senders_.size()) {}

// A message given up half-way still has chunks queued on the worker, reading
// the caller's buffer: wait for them before the buffer can go.
MessageAssembler::~MessageAssembler() {
  for (Partial& p : partial_) reset(p);
}
MessageAssembler& MessageAssembler::operator=(MessageAssembler&& other) {
  for (Partial& p : partial_) reset(p);
  senders_ = std::move(other.senders_);
  partial_ = std::move(other.partial_);
  worker_ = std::move(other.worker_);
  return *this;
}

void MessageAssembler::reset(Partial& p) {
  if (p.background && worker_) worker_->abandon(p.background);
  p.background.reset();
  p.hasher.reset();
  p.active = false;
}

std::uint64_t MessageAssembler::payload_digest(Partial& p) {
  const std::uint64_t digest = p.background ? worker_->digest(p.background) : p.hasher->digest();
  p.background.reset();
  p.hasher.reset();
  return digest;
}

std::byte* MessageAssembler::place(std::size_t source, std::size_t bytes) {
  PFC_ASSERT(source < partial_.size(), "frame from source {} of {}", source, partial_.size());
  Partial& p = partial_[source];
  if (!p.active || p.offset == p.header.payload_bytes) {  // a header, or a trailer
    p.head.resize(std::max<std::size_t>(bytes, 1));
    return p.head.data();
  }
  if (bytes > p.header.payload_bytes - p.offset) {
    reset(p);
    throw protocol::DecodeError(fmt::format("payload chunks of a {} message longer than its header announced ({} bytes)",
                                            protocol::to_string(p.header.kind), p.header.payload_bytes));
  }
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
      if (h.flags & protocol::kFlagChecksumTrailer)
        throw protocol::DecodeError(fmt::format("a {} frame carries its payload but announces a checksum trailer",
                                                protocol::to_string(h.kind)));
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
    if (h.payload_bytes >= kBackgroundHashBytes) p.background = worker_->start();
    else p.hasher = std::make_unique<protocol::PayloadHasher>();
    p.active = true;
    return false;
  }
  if (p.offset == p.header.payload_bytes) {  // the payload is in: this is its trailer
    std::uint64_t sent = 0;
    try {
      sent = protocol::decode_trailer(p.header, p.head.data(), bytes);
    } catch (...) {
      reset(p);
      throw;
    }
    protocol::take_trailer(p.header, sent);
    p.active = false;
    protocol::verify_payload_checksum(p.header, payload_digest(p));
    header = p.header;
    return true;
  }
  if (p.background) worker_->add(p.background, p.out + p.offset, bytes);
  else p.hasher->update(p.out + p.offset, bytes);
  p.offset += bytes;
  if (p.offset < p.header.payload_bytes) return false;
  if (p.header.flags & protocol::kFlagChecksumTrailer) return false;  // the trailer comes next
  p.active = false;
  protocol::verify_payload_checksum(p.header, payload_digest(p));
  header = p.header;
  return true;
}

}  // namespace pfc::transport
