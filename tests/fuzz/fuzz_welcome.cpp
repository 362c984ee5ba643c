// libFuzzer target: the coupler's welcome and a participant's hello (JSON
// payloads, protocols/README.md) decode from any text into their structs or
// a DecodeError naming the bad key. What decodes re-encodes to text that
// decodes to the same encoding again.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pp = pfc::protocol;
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const std::string once = pp::encode_welcome(pp::decode_welcome(text));
    if (pp::encode_welcome(pp::decode_welcome(once)) != once) std::abort();
  } catch (const pp::DecodeError&) {
  }
  try {
    const std::string once = pp::encode_hello(pp::decode_hello(text));
    if (pp::encode_hello(pp::decode_hello(once)) != once) std::abort();
  } catch (const pp::DecodeError&) {
  }
  return 0;
}
