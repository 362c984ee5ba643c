// libFuzzer target: the decoder must turn any byte string into a message or a
// DecodeError, never a crash, a sanitizer report or a huge allocation. A
// message it accepts encodes back to the same bytes.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  pfc::protocol::DecodeLimits limits;
  limits.max_payload_bytes = std::uint64_t{1} << 20;
  try {
    const auto m = pfc::protocol::decode_message(bytes, size, limits);
    const auto again = pfc::protocol::encode_message(m.header, m.payload.data());
    if (again.size() != size || std::memcmp(again.data(), data, size) != 0) std::abort();  // not a round trip
    if (m.header.kind == pfc::protocol::MessageKind::hello)
      (void)pfc::protocol::decode_hello(std::string(reinterpret_cast<const char*>(m.payload.data()), m.payload.size()));
  } catch (const pfc::protocol::DecodeError&) {
  }
  try {
    (void)pfc::protocol::decode_hello(std::string(reinterpret_cast<const char*>(data), size));
  } catch (const pfc::protocol::DecodeError&) {
  }
  return 0;
}
