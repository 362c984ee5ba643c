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
  check_senders_ = other.check_senders_;
  partial_ = std::move(other.partial_);
  worker_ = std::move(other.worker_);
  return *this;
}

void MessageAssembler::reset(Partial& p) {
  if (p.background && worker_) worker_->abandon(p.background);
  p.background.reset();
  p.hasher.reset();
  p.frames.clear();  // after abandon(): the worker no longer reads them
  p.active = false;
}

std::uint64_t MessageAssembler::payload_digest(Partial& p) {
  const std::uint64_t digest = p.background ? worker_->digest(p.background) : p.hasher->digest();
  p.background.reset();
  p.hasher.reset();
  return digest;
}

MessageAssembler MessageAssembler::keeping_frames(std::size_t sources) {
  MessageAssembler a(std::vector<std::uint16_t>(sources, protocol::kCoupler));
  a.check_senders_ = false;
  return a;
}

std::byte* MessageAssembler::place(std::size_t source, std::size_t bytes) {
  PFC_ASSERT(source < partial_.size(), "frame from source {} of {}", source, partial_.size());
  Partial& p = partial_[source];
  if (!p.active || p.offset == p.header.payload_bytes) {  // a header, or a trailer
    p.head.resize(std::max<std::size_t>(bytes, 1));
    return p.head.data();
  }
  check_chunk(p, bytes);
  return p.out + p.offset;
}

protocol::Header MessageAssembler::first_header(std::size_t source, const std::byte* data, std::size_t bytes) const {
  if (bytes < protocol::kHeaderSize)
    throw protocol::DecodeError(
        fmt::format("header frame of {} bytes, expected at least {}", bytes, protocol::kHeaderSize));
  const protocol::Header h = protocol::decode_header(data, protocol::kHeaderSize);
  if (check_senders_ && h.sender != senders_[source])
    throw protocol::DecodeError(fmt::format("a {} message from participant {} claims to come from {}",
                                            protocol::to_string(h.kind), senders_[source], h.sender));
  if (bytes > protocol::kHeaderSize) {  // header and payload in one frame
    const std::size_t inline_bytes = bytes - protocol::kHeaderSize;
    if (inline_bytes != h.payload_bytes)
      throw protocol::DecodeError(fmt::format("a {} frame carries {} payload bytes, its header announced {}",
                                              protocol::to_string(h.kind), inline_bytes, h.payload_bytes));
    if (h.flags & protocol::kFlagChecksumTrailer)
      throw protocol::DecodeError(
          fmt::format("a {} frame carries its payload but announces a checksum trailer", protocol::to_string(h.kind)));
  }
  return h;
}

void MessageAssembler::start_payload(Partial& p, const protocol::Header& h, std::byte* out) {
  p.header = h;
  p.out = out;
  p.offset = 0;
  p.frames.clear();
  if (h.payload_bytes >= kBackgroundHashBytes)
    p.background = worker_->start();
  else
    p.hasher = std::make_unique<protocol::PayloadHasher>();
  p.active = true;
}

void MessageAssembler::check_chunk(Partial& p, std::size_t bytes) {
  if (bytes <= p.header.payload_bytes - p.offset) return;
  reset(p);
  throw protocol::DecodeError(fmt::format("payload chunks of a {} message longer than its header announced ({} bytes)",
                                          protocol::to_string(p.header.kind), p.header.payload_bytes));
}

void MessageAssembler::take_chunk(Partial& p, const std::byte* data, std::size_t bytes) {
  if (p.background)
    worker_->add(p.background, data, bytes);
  else
    p.hasher->update(data, bytes);
  p.offset += bytes;
}

void MessageAssembler::take_trailer(Partial& p, const std::byte* data, std::size_t bytes) {
  std::uint64_t sent = 0;
  try {
    sent = protocol::decode_trailer(p.header, data, bytes);
  } catch (...) {
    reset(p);
    throw;
  }
  protocol::take_trailer(p.header, sent);
  p.active = false;
  protocol::verify_payload_checksum(p.header, payload_digest(p));
}

bool MessageAssembler::payload_complete(Partial& p) {
  if (p.offset < p.header.payload_bytes) return false;
  if (p.header.flags & protocol::kFlagChecksumTrailer) return false;  // the trailer comes next
  p.active = false;
  protocol::verify_payload_checksum(p.header, payload_digest(p));
  return true;
}

bool MessageAssembler::arrived(std::size_t source, std::size_t bytes, const PayloadSink& sink,
                               protocol::Header& header) {
  Partial& p = partial_[source];
  if (!p.active) {
    const protocol::Header h = first_header(source, p.head.data(), bytes);
    if (bytes > protocol::kHeaderSize) {  // header and payload in one frame
      std::byte* out = sink(h);
      std::memcpy(out, p.head.data() + protocol::kHeaderSize, h.payload_bytes);
      protocol::verify_payload_checksum(h, protocol::checksum(out, h.payload_bytes));
      header = h;
      return true;
    }
    if (h.payload_bytes == 0) {
      header = h;
      return true;
    }
    start_payload(p, h, sink(h));
    return false;
  }
  if (p.offset == p.header.payload_bytes) {  // the payload is in: this is its trailer
    take_trailer(p, p.head.data(), bytes);
    header = p.header;
    return true;
  }
  take_chunk(p, p.out + p.offset, bytes);
  if (!payload_complete(p)) return false;
  header = p.header;
  return true;
}

bool MessageAssembler::arrived(std::size_t source, const Frame& frame, HubMessage& message) {
  PFC_ASSERT(source < partial_.size(), "frame from source {} of {}", source, partial_.size());
  Partial& p = partial_[source];
  if (!p.active) {
    const protocol::Header h = first_header(source, frame.data(), frame.size());
    message.header = h;
    message.payload.clear();
    if (frame.size() > protocol::kHeaderSize) {  // header and payload in one frame: the payload is its rest
      const std::byte* payload = frame.data() + protocol::kHeaderSize;
      protocol::verify_payload_checksum(h, protocol::checksum(payload, h.payload_bytes));
      message.payload.emplace_back(frame.owner(), payload, h.payload_bytes);
      return true;
    }
    if (h.payload_bytes == 0) return true;
    start_payload(p, h, nullptr);
    return false;
  }
  if (p.offset == p.header.payload_bytes) {  // the payload is in: this is its trailer
    take_trailer(p, frame.data(), frame.size());
  } else {
    check_chunk(p, frame.size());
    p.frames.push_back(frame);  // kept: a background hash reads it until the digest
    take_chunk(p, frame.data(), frame.size());
    if (!payload_complete(p)) return false;
  }
  message.header = p.header;
  message.payload = std::move(p.frames);
  p.frames.clear();
  return true;
}

std::vector<std::byte> HubMessage::payload_bytes() const {
  std::vector<std::byte> bytes;
  bytes.reserve(header.payload_bytes);
  for (const Frame& f : payload) bytes.insert(bytes.end(), f.data(), f.data() + f.size());
  return bytes;
}

}  // namespace pfc::transport
