#pragma once
// Encoding and decoding of wire-protocol messages (protocols/README.md).
// The decoder validates before it trusts: a truncated, oversized, wrong-version
// or corrupted message gives a DecodeError with a clear message, never a crash
// and never an allocation larger than the limit.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "pfc/protocol/header.hpp"

namespace pfc::protocol {

class DecodeError : public std::runtime_error {
 public:
  explicit DecodeError(const std::string& what) : std::runtime_error(what) {}
};

struct DecodeLimits {
  // Largest payload a receiver accepts: 4 GiB by default (5e8 doubles); a header
  // announcing more is refused before any allocation.
  std::uint64_t max_payload_bytes = std::uint64_t{4} << 30;
};

// Writes the header's 96 wire bytes, computing header_checksum over the first 88.
void encode_header(Header header, std::byte* out);

// Reads and checks a header: size, magic, version, header checksum, kind, element
// type, rank, shape/length consistency, limit. Does not check the payload.
Header decode_header(const std::byte* data, std::size_t size, const DecodeLimits& limits = {});

// XXH3-64 of payload bytes, in one go or streamed over chunks; 0 for no bytes.
std::uint64_t checksum(const void* data, std::size_t bytes);
class PayloadHasher {
 public:
  PayloadHasher();
  ~PayloadHasher();
  PayloadHasher(const PayloadHasher&) = delete;
  PayloadHasher& operator=(const PayloadHasher&) = delete;
  void update(const void* data, std::size_t bytes);
  std::uint64_t digest() const;

 private:
  void* state_;  // XXH3_state_t, kept out of this header
  std::uint64_t bytes_ = 0;
};

// Throws DecodeError when the payload's checksum is not the header's.
void verify_payload_checksum(const Header& header, std::uint64_t computed);

// Sets element type, rank, shape and payload_bytes of a header for an array of
// the given shape; payload_checksum 0 (describe_shape: the transport computes
// it, ClientTransport::send_data) or the payload's XXH3-64 (describe_payload).
void describe_shape(Header& header, ElementType type, const std::vector<std::uint64_t>& shape);
void describe_payload(Header& header, ElementType type, const std::vector<std::uint64_t>& shape, const void* data);

// Where a sender puts the payload checksum: in the header (a payload in the
// header's frame; clears the trailer flag), or in a trailer after the chunks
// (sets the flag, header checksum 0). A receiver that has checked a trailer
// moves its checksum into the header and clears the flag (take_trailer), so the
// message reads as if the checksum had come in the header.
void checksum_in_header(Header& header, const void* payload);
void checksum_in_trailer(Header& header);
void take_trailer(Header& header, std::uint64_t payload_checksum);

// The checksum trailer (kFlagChecksumTrailer): 16 bytes after a chunked payload.
// decode_trailer throws DecodeError naming the message when `size` bytes are
// not a trailer.
void encode_trailer(std::uint64_t payload_checksum, std::byte* out);
std::uint64_t decode_trailer(const Header& header, const std::byte* data, std::size_t size);

// A whole message in one contiguous buffer: the form used by traces, tests and the fuzzer.
struct Message {
  Header header;
  std::vector<std::byte> payload;
};
std::vector<std::byte> encode_message(const Header& header, const void* payload);
Message decode_message(const std::byte* data, std::size_t size, const DecodeLimits& limits = {});

}  // namespace pfc::protocol
