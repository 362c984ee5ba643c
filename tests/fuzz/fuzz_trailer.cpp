// libFuzzer target: the checksum trailer that follows a chunked payload
// (protocols/README.md). Input: a 96-byte header, then the frame taken as its
// trailer. decode_trailer accepts exactly the bytes encode_trailer writes and
// refuses everything else with a DecodeError.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "pfc/protocol/codec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pp = pfc::protocol;
  const auto* bytes = reinterpret_cast<const std::byte*>(data);
  pp::Header header;
  header.kind = pp::MessageKind::data;
  std::size_t used = 0;
  if (size >= pp::kHeaderSize) {
    try {
      header = pp::decode_header(bytes, pp::kHeaderSize);
      used = pp::kHeaderSize;
    } catch (const pp::DecodeError&) {
    }
  }
  try {
    const std::uint64_t checksum = pp::decode_trailer(header, bytes + used, size - used);
    std::byte again[pp::kTrailerSize];
    pp::encode_trailer(checksum, again);
    if (size - used != pp::kTrailerSize || std::memcmp(again, bytes + used, pp::kTrailerSize) != 0) std::abort();
    pp::take_trailer(header, checksum);
    if ((header.flags & pp::kFlagChecksumTrailer) != 0 || header.payload_checksum != checksum) std::abort();
  } catch (const pp::DecodeError&) {
  }
  return 0;
}
