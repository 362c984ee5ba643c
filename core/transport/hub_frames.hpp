#pragma once
// How a hub frames a message for a participant (internal to the transports):
// header and payload in one frame up to kInlineBytes, else the header frame
// and chunks of kChunkBytes, copied (the coupler's own messages are small).
// The header carries the payload's checksum (no trailer).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/transport/frame.hpp"

namespace pfc::transport {

inline std::vector<Frame> frames_of_message(const protocol::Header& header, const void* payload) {
  std::vector<Frame> frames;
  const auto* bytes = static_cast<const std::byte*>(payload);
  if (header.payload_bytes <= kInlineBytes) {
    const std::size_t size = protocol::kHeaderSize + header.payload_bytes;
    auto buffer = std::shared_ptr<std::byte[]>(new std::byte[size]);
    protocol::encode_header(header, buffer.get());
    if (header.payload_bytes) std::copy(bytes, bytes + header.payload_bytes, buffer.get() + protocol::kHeaderSize);
    const std::byte* data = buffer.get();
    frames.emplace_back(std::shared_ptr<const void>(buffer, data), data, size);
    return frames;
  }
  std::byte head[protocol::kHeaderSize];
  protocol::encode_header(header, head);
  frames.push_back(Frame::copy_of(head, sizeof head));
  for (std::uint64_t offset = 0; offset < header.payload_bytes; offset += kChunkBytes)
    frames.push_back(
        Frame::copy_of(bytes + offset, std::min<std::uint64_t>(kChunkBytes, header.payload_bytes - offset)));
  return frames;
}

}  // namespace pfc::transport
