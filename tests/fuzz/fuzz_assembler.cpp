// libFuzzer target: the transports' message assembler (core/transport/
// message_assembler.cpp) fed frames as a transport feeds them: place, copy,
// arrived. Input: records of [source: u8 (mod 3)][length: u16 little-endian]
// [length bytes], the frames of up to three interleaved senders. Any frame
// sequence gives whole, checksum-verified messages or a DecodeError, never a
// crash, a sanitizer report or a write outside the receiver's buffer.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <stdexcept>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/transport/message_assembler.hpp"

namespace {
constexpr std::size_t kSources = 3;
constexpr std::uint64_t kLargestPayload = std::uint64_t{1} << 20;  // what this receiver accepts
struct TooLarge {};
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace pp = pfc::protocol;
  // Sources 0 and 1 are participants 0 and 1, source 2 the coupler.
  pfc::transport::MessageAssembler assembler({0, 1, pp::kCoupler});
  std::map<std::size_t, std::vector<std::byte>> buffers;
  std::size_t source = 0;
  const pfc::transport::PayloadSink sink = [&](const pp::Header& h) -> std::byte* {
    if (h.payload_bytes > kLargestPayload) throw TooLarge{};
    std::vector<std::byte>& b = buffers[source];
    b.assign(h.payload_bytes, std::byte{0});
    return b.data();
  };
  std::size_t at = 0;
  try {
    while (at + 3 <= size) {
      source = data[at] % kSources;
      const std::size_t length = std::min<std::size_t>(data[at + 1] | (std::size_t{data[at + 2]} << 8), size - at - 3);
      at += 3;
      std::memcpy(assembler.place(source, length), data + at, length);
      at += length;
      pp::Header header;
      if (assembler.arrived(source, length, sink, header)) {
        // A whole message: its payload is in the buffer and matches its checksum.
        if ((header.flags & pp::kFlagChecksumTrailer) != 0) std::abort();
        if (header.payload_bytes > 0 &&
            pp::checksum(buffers[source].data(), header.payload_bytes) != header.payload_checksum)
          std::abort();
      }
    }
  } catch (const pp::DecodeError&) {
  } catch (const TooLarge&) {
  }
  return 0;
}
