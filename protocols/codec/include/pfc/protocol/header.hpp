#pragma once
// The fixed message header of pfc wire protocol version 2.
// The layout is specified once, in protocols/README.md; this struct is its
// in-memory form and codec.cpp writes/reads it field by field, little-endian,
// so the wire form never depends on compiler padding.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace pfc::protocol {

inline constexpr std::uint32_t kMagic = 0x31434650;  // bytes "PFC1" on the wire
inline constexpr std::uint16_t kVersion = 2;
inline constexpr std::size_t kHeaderSize = 96;     // bytes on the wire
inline constexpr int kMaxRank = 4;                 // array dimensions a message may carry
inline constexpr std::uint16_t kCoupler = 0xFFFF;  // sender/receiver id of the coupler
inline constexpr std::uint32_t kNoField = 0xFFFFFFFF;
inline constexpr std::uint64_t kNoSyncPoint = 0xFFFFFFFFFFFFFFFFull;

// Header flags (protocols/README.md, "Checksum trailer").
// checksum_trailer: the payload follows the header frame in chunks and its
// XXH3-64 comes after them in a trailer frame (payload_checksum is 0 in the
// header). The sender can then hash while the transport moves the chunks.
inline constexpr std::uint16_t kFlagChecksumTrailer = 0x0001;
inline constexpr std::uint16_t kKnownFlags = kFlagChecksumTrailer;
inline constexpr std::uint32_t kTrailerMagic = 0x54434650;  // bytes "PFCT" on the wire
inline constexpr std::size_t kTrailerSize = 16;             // magic u32, reserved u32 (0), payload checksum u64

enum class MessageKind : std::uint16_t {
  hello = 1,      // participant -> coupler: name, role, version, offers, needs, case hash (JSON)
  welcome = 2,    // coupler -> participant: accepted; its index, field ids, windows (JSON)
  advance = 3,    // coupler -> participant: compute window `sync_point` from `time`
  data = 4,       // field values; `field` names it, payload holds the array
  ack = 5,        // participant -> coupler: window `sync_point` done, all its data sent
  error = 6,      // either way: the run stops; payload is a UTF-8 message
  bye = 7,        // coupler -> participant: the run ended normally; participant -> coupler: leaving
  heartbeat = 8,  // participant -> coupler: still computing (resets the silence timeout)
};
inline constexpr std::uint16_t kMinKind = 1, kMaxKind = 8;

enum class ElementType : std::uint8_t {
  none = 0,  // no payload
  u8 = 1,    // bytes (JSON and UTF-8 text travel as u8)
  i32 = 2,
  i64 = 3,
  f32 = 4,
  f64 = 5,
};
inline constexpr std::uint8_t kMaxElementType = 5;

std::size_t element_size(ElementType t);    // 0 for none
std::string_view to_string(MessageKind k);  // "data", ...; "unknown" when out of range
std::string_view to_string(ElementType t);  // "f64", ...

struct Header {
  std::uint32_t magic = kMagic;
  std::uint16_t version = kVersion;
  MessageKind kind = MessageKind::data;
  std::uint16_t sender = kCoupler;  // participant index in the case file, or kCoupler
  std::uint16_t receiver = kCoupler;
  std::uint32_t field = kNoField;           // field id (index in the case's field table)
  std::uint64_t sync_point = kNoSyncPoint;  // window index
  double time = 0;                          // simulation time at the window start [s]
  ElementType element_type = ElementType::none;
  std::uint8_t rank = 0;                        // number of used entries in shape
  std::uint16_t flags = 0;                      // kFlag* bits; 0 for a message with its checksum here
  std::array<std::uint64_t, kMaxRank> shape{};  // extents; unused entries 0
  std::uint64_t payload_bytes = 0;              // = product(shape[0..rank)) * element_size
  std::uint64_t payload_checksum = 0;           // XXH3-64 of the payload bytes (0 with kFlagChecksumTrailer)
  std::uint64_t header_checksum = 0;            // XXH3-64 of the 88 header bytes before it

  std::uint64_t element_count() const;  // product of the used extents (1 for rank 0 with a type)
};

}  // namespace pfc::protocol
