// Wire form of the header: protocols/README.md, "Header layout". Every field is
// written at a fixed offset, little-endian, with memcpy (no struct punning).
#include "pfc/protocol/codec.hpp"

#include <fmt/format.h>
#ifdef PFC_HAVE_XXH_DISPATCH
#include <xxh_x86dispatch.h>  // XXH3_64bits* become their AVX2/AVX-512 run-time dispatched forms
#else
#include <xxhash.h>
#endif

#include <cstring>
#include <limits>

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
#error "pfc's codec writes host-order fields and assumes a little-endian host"
#endif

namespace pfc::protocol {
namespace {

// Offsets of the wire layout (protocols/README.md).
constexpr std::size_t kOffMagic = 0, kOffVersion = 4, kOffKind = 6, kOffSender = 8, kOffReceiver = 10, kOffField = 12,
                      kOffSyncPoint = 16, kOffTime = 24, kOffElementType = 32, kOffRank = 33, kOffFlags = 34,
                      kOffReserved = 36, kOffShape = 40, kOffPayloadBytes = 72, kOffPayloadChecksum = 80,
                      kOffHeaderChecksum = 88;
static_assert(kOffShape + 8 * kMaxRank == kOffPayloadBytes);
static_assert(kOffHeaderChecksum + 8 == kHeaderSize);

template <class T>
void put(std::byte* out, std::size_t offset, T value) {
  std::memcpy(out + offset, &value, sizeof(T));
}
template <class T>
T get(const std::byte* in, std::size_t offset) {
  T value;
  std::memcpy(&value, in + offset, sizeof(T));
  return value;
}

}  // namespace

void encode_header(Header h, std::byte* out) {
  put(out, kOffMagic, h.magic);
  put(out, kOffVersion, h.version);
  put(out, kOffKind, static_cast<std::uint16_t>(h.kind));
  put(out, kOffSender, h.sender);
  put(out, kOffReceiver, h.receiver);
  put(out, kOffField, h.field);
  put(out, kOffSyncPoint, h.sync_point);
  put(out, kOffTime, h.time);
  put(out, kOffElementType, static_cast<std::uint8_t>(h.element_type));
  put(out, kOffRank, h.rank);
  put(out, kOffFlags, h.flags);
  put(out, kOffReserved, std::uint32_t{0});
  for (int i = 0; i < kMaxRank; ++i) put(out, kOffShape + 8 * i, h.shape[i]);
  put(out, kOffPayloadBytes, h.payload_bytes);
  put(out, kOffPayloadChecksum, h.payload_checksum);
  put(out, kOffHeaderChecksum, XXH3_64bits(out, kOffHeaderChecksum));
}

Header decode_header(const std::byte* in, std::size_t size, const DecodeLimits& limits) {
  if (size < kHeaderSize)
    throw DecodeError(fmt::format("truncated message: {} bytes, a header alone is {}", size, kHeaderSize));
  Header h;
  h.magic = get<std::uint32_t>(in, kOffMagic);
  if (h.magic != kMagic)
    throw DecodeError(fmt::format("not a pfc message: magic 0x{:08x}, expected 0x{:08x} (\"PFC1\")", h.magic, kMagic));
  h.version = get<std::uint16_t>(in, kOffVersion);
  if (h.version != kVersion)
    throw DecodeError(
        fmt::format("protocol version {} received, this build speaks version {}; build all programs of the run from "
                    "one pfc version",
                    h.version, kVersion));
  h.header_checksum = get<std::uint64_t>(in, kOffHeaderChecksum);
  const std::uint64_t computed = XXH3_64bits(in, kOffHeaderChecksum);
  if (h.header_checksum != computed)
    throw DecodeError(
        fmt::format("corrupted header: checksum 0x{:016x}, computed 0x{:016x}", h.header_checksum, computed));
  const auto kind = get<std::uint16_t>(in, kOffKind);
  if (kind < kMinKind || kind > kMaxKind)
    throw DecodeError(fmt::format("unknown message kind {} (valid: {}..{})", kind, kMinKind, kMaxKind));
  h.kind = static_cast<MessageKind>(kind);
  h.sender = get<std::uint16_t>(in, kOffSender);
  h.receiver = get<std::uint16_t>(in, kOffReceiver);
  h.field = get<std::uint32_t>(in, kOffField);
  h.sync_point = get<std::uint64_t>(in, kOffSyncPoint);
  h.time = get<double>(in, kOffTime);
  const auto type = get<std::uint8_t>(in, kOffElementType);
  if (type > kMaxElementType)
    throw DecodeError(fmt::format("unknown element type {} (valid: 0..{})", type, kMaxElementType));
  h.element_type = static_cast<ElementType>(type);
  h.rank = get<std::uint8_t>(in, kOffRank);
  if (h.rank > kMaxRank) throw DecodeError(fmt::format("rank {} exceeds the maximum {}", h.rank, kMaxRank));
  h.flags = get<std::uint16_t>(in, kOffFlags);
  if (h.flags & ~kKnownFlags) throw DecodeError(fmt::format("unknown header flags 0x{:04x}", h.flags & ~kKnownFlags));
  if (get<std::uint32_t>(in, kOffReserved) != 0) throw DecodeError("reserved header bytes 36..39 are not zero");
  for (int i = 0; i < kMaxRank; ++i) {
    h.shape[i] = get<std::uint64_t>(in, kOffShape + 8 * i);
    if (i >= h.rank && h.shape[i] != 0)
      throw DecodeError(fmt::format("shape[{}] = {} is set beyond rank {}", i, h.shape[i], h.rank));
  }
  h.payload_bytes = get<std::uint64_t>(in, kOffPayloadBytes);
  h.payload_checksum = get<std::uint64_t>(in, kOffPayloadChecksum);
  if ((h.flags & kFlagChecksumTrailer) && (h.payload_bytes == 0 || h.payload_checksum != 0))
    throw DecodeError(
        fmt::format("a checksum trailer is announced for a message with {} payload bytes and header "
                    "payload checksum 0x{:016x} (needs a payload and 0)",
                    h.payload_bytes, h.payload_checksum));
  if (h.payload_bytes > limits.max_payload_bytes)
    throw DecodeError(
        fmt::format("payload of {} bytes exceeds the limit of {} bytes", h.payload_bytes, limits.max_payload_bytes));
  // The shape must account for the payload exactly, computed without overflow.
  const std::uint64_t esize = element_size(h.element_type);
  if (esize == 0) {
    if (h.payload_bytes != 0 || h.rank != 0)
      throw DecodeError(fmt::format("element type none with rank {} and {} payload bytes", h.rank, h.payload_bytes));
  } else {
    std::uint64_t bytes = esize;
    for (int i = 0; i < h.rank; ++i) {
      if (h.shape[i] != 0 && bytes > std::numeric_limits<std::uint64_t>::max() / h.shape[i])
        throw DecodeError("shape overflows 64 bits");
      bytes *= h.shape[i];
    }
    if (bytes != h.payload_bytes)
      throw DecodeError(fmt::format("shape and element type give {} bytes, header says {}", bytes, h.payload_bytes));
  }
  return h;
}

// No payload, checksum 0: a header without payload needs no hashing.
std::uint64_t checksum(const void* data, std::size_t bytes) { return bytes ? XXH3_64bits(data, bytes) : 0; }

PayloadHasher::PayloadHasher() : state_(XXH3_createState()) { XXH3_64bits_reset(static_cast<XXH3_state_t*>(state_)); }
PayloadHasher::~PayloadHasher() { XXH3_freeState(static_cast<XXH3_state_t*>(state_)); }
void PayloadHasher::update(const void* data, std::size_t bytes) {
  XXH3_64bits_update(static_cast<XXH3_state_t*>(state_), data, bytes);
  bytes_ += bytes;
}
std::uint64_t PayloadHasher::digest() const {
  return bytes_ ? XXH3_64bits_digest(static_cast<XXH3_state_t*>(state_)) : 0;
}

void verify_payload_checksum(const Header& h, std::uint64_t computed) {
  if (computed != h.payload_checksum)
    throw DecodeError(fmt::format(
        "corrupted payload of {} {} message (field {}, sync point {}): checksum 0x{:016x}, computed 0x{:016x}",
        h.payload_bytes, to_string(h.kind), h.field, h.sync_point, h.payload_checksum, computed));
}

void checksum_in_header(Header& h, const void* payload) {
  h.flags &= static_cast<std::uint16_t>(~kFlagChecksumTrailer);
  h.payload_checksum = checksum(payload, h.payload_bytes);
}

void checksum_in_trailer(Header& h) {
  h.flags |= kFlagChecksumTrailer;
  h.payload_checksum = 0;
}

void take_trailer(Header& h, std::uint64_t payload_checksum) {
  h.flags &= static_cast<std::uint16_t>(~kFlagChecksumTrailer);
  h.payload_checksum = payload_checksum;
}

void encode_trailer(std::uint64_t payload_checksum, std::byte* out) {
  put(out, 0, kTrailerMagic);
  put(out, 4, std::uint32_t{0});
  put(out, 8, payload_checksum);
}

std::uint64_t decode_trailer(const Header& h, const std::byte* in, std::size_t size) {
  if (size != kTrailerSize || get<std::uint32_t>(in, 0) != kTrailerMagic || get<std::uint32_t>(in, 4) != 0)
    throw DecodeError(
        fmt::format("the {} message (field {}, sync point {}) announced a checksum trailer after its {} "
                    "payload bytes, but the next frame ({} bytes) is not one",
                    to_string(h.kind), h.field, h.sync_point, h.payload_bytes, size));
  return get<std::uint64_t>(in, 8);
}

void describe_shape(Header& h, ElementType type, const std::vector<std::uint64_t>& shape) {
  if (shape.size() > static_cast<std::size_t>(kMaxRank))
    throw std::invalid_argument(fmt::format("an array of rank {} cannot be sent (at most {})", shape.size(), kMaxRank));
  h.element_type = type;
  h.rank = static_cast<std::uint8_t>(shape.size());
  h.shape.fill(0);
  std::uint64_t bytes = element_size(type);
  for (std::size_t i = 0; i < shape.size(); ++i) {
    h.shape[i] = shape[i];
    bytes *= shape[i];
  }
  if (type == ElementType::none) bytes = 0;
  h.payload_bytes = bytes;
  h.payload_checksum = 0;
}

void describe_payload(Header& h, ElementType type, const std::vector<std::uint64_t>& shape, const void* data) {
  describe_shape(h, type, shape);
  h.payload_checksum = checksum(data, h.payload_bytes);
}

std::vector<std::byte> encode_message(const Header& h, const void* payload) {
  std::vector<std::byte> out(kHeaderSize + h.payload_bytes);
  encode_header(h, out.data());
  if (h.payload_bytes) std::memcpy(out.data() + kHeaderSize, payload, h.payload_bytes);
  return out;
}

Message decode_message(const std::byte* data, std::size_t size, const DecodeLimits& limits) {
  Message m;
  m.header = decode_header(data, size, limits);
  if (m.header.flags & kFlagChecksumTrailer)
    throw DecodeError(
        "a whole message carries its payload checksum in the header; the checksum trailer flag is for "
        "chunked frames");
  const std::size_t have = size - kHeaderSize;
  if (have < m.header.payload_bytes)
    throw DecodeError(fmt::format("truncated payload: {} of {} bytes", have, m.header.payload_bytes));
  if (have > m.header.payload_bytes)
    throw DecodeError(fmt::format("{} bytes after the end of the announced payload", have - m.header.payload_bytes));
  verify_payload_checksum(m.header, checksum(data + kHeaderSize, m.header.payload_bytes));
  m.payload.assign(data + kHeaderSize, data + size);
  return m;
}

}  // namespace pfc::protocol
