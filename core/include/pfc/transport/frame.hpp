#pragma once
// A frame is one piece of a message in transit: the 96-byte header or one
// payload chunk of at most kChunkBytes (or a header with its payload, up to
// kInlineBytes). Frames share their bytes (refcounted), so a chunk goes to
// several receivers (the consumers, the coupler's trace) without being copied.
#include <cstddef>
#include <cstring>
#include <memory>

namespace pfc::transport {

// Large arrays travel as 1 MiB chunks: ZeroMQ moves frames of this size much
// faster than one frame of the whole array (docs/benchmarks.md, section "Why the transports are built as they are"),
// and chunks let the receiver check and place the array while the rest is
// still arriving.
inline constexpr std::size_t kChunkBytes = std::size_t{1} << 20;
// A message whose payload is at most this large travels as one frame, header
// and payload together: one transport message per hop instead of two halves the
// fixed cost of a small exchange (protocols/README.md, "Messages and frames").
inline constexpr std::size_t kInlineBytes = std::size_t{256} << 10;

class Frame {
 public:
  Frame() = default;
  Frame(std::shared_ptr<const void> owner, const std::byte* data, std::size_t size)
      : owner_(std::move(owner)), data_(data), size_(size) {}

  static Frame copy_of(const void* data, std::size_t size) {
    auto buffer = std::shared_ptr<std::byte[]>(new std::byte[size ? size : 1]);
    if (size) std::memcpy(buffer.get(), data, size);
    const std::byte* p = buffer.get();
    return Frame(std::shared_ptr<const void>(buffer, p), p, size);
  }

  const std::byte* data() const { return data_; }
  std::size_t size() const { return size_; }
  const std::shared_ptr<const void>& owner() const { return owner_; }
  bool empty() const { return data_ == nullptr; }

 private:
  std::shared_ptr<const void> owner_;
  const std::byte* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace pfc::transport
