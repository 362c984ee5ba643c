// Wire protocol v2 (protocols/README.md): round trip and every malformed message.
#include <gtest/gtest.h>

#include <xxhash.h>  // the library's portable entry points: the reference for the codec's checksum

#include <cstring>
#include <numeric>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"

using namespace pfc::protocol;

namespace {

Header data_header(const std::vector<double>& values) {
  Header h;
  h.kind = MessageKind::data;
  h.sender = 2;
  h.receiver = 0;
  h.field = 3;
  h.sync_point = 41;
  h.time = 0.041;
  describe_payload(h, ElementType::f64, {values.size()}, values.data());
  return h;
}

std::vector<double> iota_values(std::size_t n) {
  std::vector<double> v(n);
  std::iota(v.begin(), v.end(), 0.5);
  return v;
}

// Re-seals a header after a test edits its bytes, so only the intended fault remains.
void reseal(std::vector<std::byte>& wire) {
  const auto sum = checksum(wire.data(), 88);
  std::memcpy(wire.data() + 88, &sum, 8);
}

template <class T>
void poke(std::vector<std::byte>& wire, std::size_t offset, T value) {
  std::memcpy(wire.data() + offset, &value, sizeof value);
}

void expect_decode_error(const std::vector<std::byte>& wire, const std::string& fragment,
                         const DecodeLimits& limits = {}) {
  try {
    decode_message(wire.data(), wire.size(), limits);
    FAIL() << "decoded a bad message; expected an error containing '" << fragment << "'";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(Codec, HeaderIsNinetySixBytesAndStartsWithMagic) {
  const auto values = iota_values(3);
  const auto wire = encode_message(data_header(values), values.data());
  ASSERT_EQ(wire.size(), kHeaderSize + 3 * sizeof(double));
  EXPECT_EQ(std::memcmp(wire.data(), "PFC1", 4), 0);
}

TEST(Codec, RoundTripKeepsEveryHeaderFieldAndPayloadBitwise) {
  const auto values = iota_values(100000);
  const Header h = data_header(values);
  const auto wire = encode_message(h, values.data());
  const Message m = decode_message(wire.data(), wire.size());
  EXPECT_EQ(m.header.kind, MessageKind::data);
  EXPECT_EQ(m.header.sender, 2);
  EXPECT_EQ(m.header.receiver, 0);
  EXPECT_EQ(m.header.field, 3u);
  EXPECT_EQ(m.header.sync_point, 41u);
  EXPECT_EQ(m.header.time, 0.041);
  EXPECT_EQ(m.header.element_type, ElementType::f64);
  EXPECT_EQ(m.header.rank, 1);
  EXPECT_EQ(m.header.shape[0], 100000u);
  EXPECT_EQ(m.header.payload_bytes, 800000u);
  ASSERT_EQ(m.payload.size(), 800000u);
  EXPECT_EQ(std::memcmp(m.payload.data(), values.data(), 800000), 0);
}

TEST(Codec, RoundTripOfRankTwoAndEmptyMessages) {
  std::vector<float> v(4 * 3, 1.5f);
  Header h;
  h.kind = MessageKind::data;
  describe_payload(h, ElementType::f32, {4, 3}, v.data());
  auto wire = encode_message(h, v.data());
  auto m = decode_message(wire.data(), wire.size());
  EXPECT_EQ(m.header.rank, 2);
  EXPECT_EQ(m.header.element_count(), 12u);

  Header ack;
  ack.kind = MessageKind::ack;
  wire = encode_message(ack, nullptr);
  m = decode_message(wire.data(), wire.size());
  EXPECT_EQ(m.header.kind, MessageKind::ack);
  EXPECT_EQ(m.header.payload_bytes, 0u);
  EXPECT_EQ(m.header.payload_checksum, 0u);
}

TEST(Codec, TruncatedHeaderIsAnError) {
  const auto values = iota_values(2);
  auto wire = encode_message(data_header(values), values.data());
  wire.resize(50);
  expect_decode_error(wire, "truncated message: 50 bytes");
}

TEST(Codec, TruncatedPayloadIsAnError) {
  const auto values = iota_values(10);
  auto wire = encode_message(data_header(values), values.data());
  wire.resize(wire.size() - 8);
  expect_decode_error(wire, "truncated payload: 72 of 80 bytes");
}

TEST(Codec, TrailingBytesAreAnError) {
  const auto values = iota_values(1);
  auto wire = encode_message(data_header(values), values.data());
  wire.push_back(std::byte{0});
  expect_decode_error(wire, "1 bytes after the end");
}

TEST(Codec, WrongMagicIsAnError) {
  const auto values = iota_values(1);
  auto wire = encode_message(data_header(values), values.data());
  wire[0] = std::byte{'X'};
  expect_decode_error(wire, "not a pfc message");
}

TEST(Codec, WrongVersionNamesBothVersions) {
  const auto values = iota_values(1);
  auto wire = encode_message(data_header(values), values.data());
  poke<std::uint16_t>(wire, 4, 1);
  reseal(wire);
  expect_decode_error(wire, "protocol version 1 received, this build speaks version 2");
}

TEST(Codec, CorruptedHeaderFailsItsChecksum) {
  const auto values = iota_values(1);
  auto wire = encode_message(data_header(values), values.data());
  wire[20] ^= std::byte{0x01};  // a bit of the sync point
  expect_decode_error(wire, "corrupted header");
}

TEST(Codec, CorruptedPayloadFailsItsChecksum) {
  const auto values = iota_values(1000);
  auto wire = encode_message(data_header(values), values.data());
  wire[kHeaderSize + 4000] ^= std::byte{0x10};
  expect_decode_error(wire, "corrupted payload");
}

TEST(Codec, UnknownKindAndElementTypeAreErrors) {
  const auto values = iota_values(1);
  auto wire = encode_message(data_header(values), values.data());
  poke<std::uint16_t>(wire, 6, 99);
  reseal(wire);
  expect_decode_error(wire, "unknown message kind 99");
  wire = encode_message(data_header(values), values.data());
  poke<std::uint8_t>(wire, 32, 17);
  reseal(wire);
  expect_decode_error(wire, "unknown element type 17");
}

TEST(Codec, ShapeThatDisagreesWithLengthIsAnError) {
  const auto values = iota_values(4);
  auto wire = encode_message(data_header(values), values.data());
  poke<std::uint64_t>(wire, 40, 5);  // shape[0] = 5 doubles, but 32 payload bytes
  reseal(wire);
  expect_decode_error(wire, "give 40 bytes, header says 32");
}

TEST(Codec, OversizedPayloadIsRefusedBeforeAnyAllocation) {
  // A 96-byte header announcing 2^40 doubles: refused from the header alone.
  Header h;
  h.kind = MessageKind::data;
  h.element_type = ElementType::f64;
  h.rank = 1;
  h.shape[0] = std::uint64_t{1} << 40;
  h.payload_bytes = h.shape[0] * 8;
  std::vector<std::byte> wire(kHeaderSize);
  encode_header(h, wire.data());
  expect_decode_error(wire, "exceeds the limit");
  DecodeLimits small;
  small.max_payload_bytes = 1000;
  const auto values = iota_values(200);
  const auto ok = encode_message(data_header(values), values.data());
  expect_decode_error(ok, "payload of 1600 bytes exceeds the limit of 1000 bytes", small);
}

TEST(Codec, ShapeOverflowIsAnError) {
  Header h;
  h.kind = MessageKind::data;
  h.element_type = ElementType::f64;
  h.rank = 2;
  h.shape[0] = std::uint64_t{1} << 40;
  h.shape[1] = std::uint64_t{1} << 40;
  h.payload_bytes = 0;
  std::vector<std::byte> wire(kHeaderSize);
  encode_header(h, wire.data());
  expect_decode_error(wire, "overflows");
}

TEST(Codec, RankAboveFourAndShapeBeyondRankAreErrors) {
  const auto values = iota_values(1);
  auto wire = encode_message(data_header(values), values.data());
  poke<std::uint8_t>(wire, 33, 5);
  reseal(wire);
  expect_decode_error(wire, "rank 5 exceeds the maximum 4");
  wire = encode_message(data_header(values), values.data());
  poke<std::uint64_t>(wire, 48, 7);  // shape[1] with rank 1
  reseal(wire);
  expect_decode_error(wire, "shape[1] = 7 is set beyond rank 1");
}

TEST(Codec, StreamedChecksumEqualsOneShot) {
  const auto values = iota_values(5000);
  PayloadHasher hasher;
  const auto* bytes = reinterpret_cast<const std::byte*>(values.data());
  hasher.update(bytes, 1000);
  hasher.update(bytes + 1000, values.size() * 8 - 1000);
  EXPECT_EQ(hasher.digest(), checksum(values.data(), values.size() * 8));
}

// The codec hashes with xxHash's run-time dispatched AVX2/AVX-512 code where the
// library has it (cmake/Dependencies.cmake). The wire needs plain XXH3-64 with
// seed 0, whatever unit computes it: every length class of XXH3 (1-3, 4-8,
// 9-16, 17-128, 129-240 bytes, then stripes, 1 KiB blocks and beyond) and
// every way the codec feeds it (one shot, 1 MiB slices, odd pieces) must agree
// with the library's portable functions.
TEST(Codec, ChecksumIsPlainXxh3ForEveryLengthAndSlicing) {
  std::vector<std::uint8_t> bytes((std::size_t{4} << 20) + 4099);
  std::uint64_t state = 2654435761u;
  for (auto& b : bytes) {
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    b = static_cast<std::uint8_t>(state >> 56);
  }
  for (std::size_t n : {std::size_t{1}, std::size_t{3}, std::size_t{8}, std::size_t{16}, std::size_t{17},
                        std::size_t{128}, std::size_t{129}, std::size_t{240}, std::size_t{241}, std::size_t{1024},
                        std::size_t{1025}, std::size_t{65536 + 5}, bytes.size()}) {
    const std::uint64_t reference = XXH3_64bits(bytes.data(), n);
    EXPECT_EQ(checksum(bytes.data(), n), reference) << n << " bytes in one go";
    for (std::size_t slice : {std::size_t{1} << 20, std::size_t{4093}}) {
      PayloadHasher hasher;
      for (std::size_t at = 0; at < n; at += slice)
        hasher.update(reinterpret_cast<const std::byte*>(bytes.data()) + at, std::min(slice, n - at));
      EXPECT_EQ(hasher.digest(), reference) << n << " bytes in slices of " << slice;
    }
  }
}

TEST(Handshake, HelloAndWelcomeRoundTrip) {
  Hello h{"dem",
          "dem",
          kVersion,
          {"particle_state"},
          {"particle_forces", "body_kinematics"},
          "0123456789abcdef",
          42,
          "host",
          "ipc:///tmp/pfc-1/dem.ipc"};
  const Hello back = decode_hello(encode_hello(h));
  EXPECT_EQ(back.name, "dem");
  EXPECT_EQ(back.needs.size(), 2u);
  EXPECT_EQ(back.case_hash, "0123456789abcdef");
  EXPECT_EQ(back.data_endpoint, "ipc:///tmp/pfc-1/dem.ipc");
  Welcome w;
  w.participant_index = 1;
  w.fields = {{"particle_state", 0}, {"particle_forces", 1}};
  w.window = 1e-3;
  w.num_windows = 100;
  w.substeps = 100;
  const Welcome wb = decode_welcome(encode_welcome(w));
  EXPECT_EQ(wb.fields.at(1).name, "particle_forces");
  EXPECT_EQ(wb.substeps, 100);
}

TEST(Handshake, MalformedHelloNamesTheProblem) {
  EXPECT_THROW(decode_hello("{not json"), DecodeError);
  try {
    decode_hello(R"({"name": "dem"})");
    FAIL();
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("lacks the key 'role'"), std::string::npos) << e.what();
  }
}

// An integer key holding a float, a negative or an out-of-range number is a
// DecodeError naming the key and the range (the fuzzer found a hello whose
// protocol_version 2.6e48 reached a narrowing conversion).
TEST(Handshake, IntegerKeysOutOfRangeAreRefused) {
  const std::string base = encode_hello(Hello{"dem", "dem", 2, {"particle_state"}, {}, "hash", 42, "node1", ""});
  const auto with = [&](const std::string& value) {
    std::string text = base;
    const std::string key = "\"protocol_version\":2";
    const auto at = text.find(key);
    EXPECT_NE(at, std::string::npos) << text;
    return text.replace(at, key.size(), "\"protocol_version\":" + value);
  };
  EXPECT_EQ(decode_hello(with("65535")).protocol_version, 65535);
  for (const std::string bad : {"2555555555555555555555555555555555555555555555555", "65536", "-1", "2.5", "\"2\""}) {
    try {
      decode_hello(with(bad));
      ADD_FAILURE() << "protocol_version " << bad << " was accepted";
    } catch (const DecodeError& e) {
      EXPECT_NE(std::string(e.what()).find("key 'protocol_version'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("not an integer in [0, 65535]"), std::string::npos) << e.what();
    }
  }
}

// Checksum trailer (kFlagChecksumTrailer): the flag's rules in the header, the
// trailer frame itself, and the whole-message form, which carries its checksum
// in the header.
TEST(Codec, UnknownHeaderFlagsAreRefused) {
  const auto values = iota_values(4);
  auto wire = encode_message(data_header(values), values.data());
  poke<std::uint16_t>(wire, 34, 0x0004);
  reseal(wire);
  expect_decode_error(wire, "unknown header flags 0x0004");
}

TEST(Codec, ATrailerNeedsAPayloadAndAZeroHeaderChecksum) {
  Header h;
  h.kind = MessageKind::data;
  h.flags = kFlagChecksumTrailer;
  std::byte wire[kHeaderSize];
  encode_header(h, wire);  // no payload
  EXPECT_THROW(decode_header(wire, kHeaderSize), DecodeError);
  const auto values = iota_values(4);
  h = data_header(values);  // a payload checksum in the header
  h.flags = kFlagChecksumTrailer;
  encode_header(h, wire);
  try {
    decode_header(wire, kHeaderSize);
    FAIL() << "a trailer flag with a header checksum was accepted";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a payload and 0"), std::string::npos) << e.what();
  }
  h.payload_checksum = 0;
  encode_header(h, wire);
  EXPECT_EQ(decode_header(wire, kHeaderSize).flags, kFlagChecksumTrailer);
}

TEST(Codec, TrailerRoundTripAndMalformedTrailers) {
  const auto values = iota_values(10);
  Header h = data_header(values);
  const std::uint64_t sum = h.payload_checksum;
  h.payload_checksum = 0;
  h.flags = kFlagChecksumTrailer;
  std::byte t[kTrailerSize];
  encode_trailer(sum, t);
  EXPECT_EQ(std::memcmp(t, "PFCT", 4), 0);
  EXPECT_EQ(decode_trailer(h, t, sizeof t), sum);
  EXPECT_THROW(decode_trailer(h, t, sizeof t - 1), DecodeError);  // truncated
  t[0] = std::byte{'X'};
  try {
    decode_trailer(h, t, sizeof t);
    FAIL() << "a trailer with a wrong magic was accepted";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("announced a checksum trailer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("sync point 41"), std::string::npos) << e.what();
  }
}

TEST(Codec, AWholeMessageCannotAnnounceATrailer) {
  const auto values = iota_values(4);
  Header h = data_header(values);
  h.payload_checksum = 0;
  h.flags = kFlagChecksumTrailer;
  const auto wire = encode_message(h, values.data());
  expect_decode_error(wire, "whole message carries its payload checksum in the header");
}

TEST(Codec, DescribeShapeLeavesTheChecksumToTheTransport) {
  const auto values = iota_values(6);
  Header h;
  describe_shape(h, ElementType::f64, {2, 3});
  EXPECT_EQ(h.payload_bytes, 48u);
  EXPECT_EQ(h.payload_checksum, 0u);
  describe_payload(h, ElementType::f64, {2, 3}, values.data());
  EXPECT_EQ(h.payload_checksum, checksum(values.data(), 48));
}
