#include "mpi_trace_copies.hpp"

#include <fmt/format.h>

#include <cstring>

#include "pfc/core/assert.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/transport/buffer_pool.hpp"
#include "pfc/transport/wait.hpp"

namespace pfc::transport {
namespace {

constexpr std::size_t kRecordHead = 8;  // u32 frame length, u32 0
constexpr std::size_t padded(std::size_t bytes) { return (bytes + 7) / 8 * 8; }

}  // namespace

void MpiTraceCopies::add(const protocol::Header& header_in, const void* payload) {
  PFC_ASSERT(header_in.payload_bytes <= kInlineBytes, "a trace copy of {} bytes for a batch (at most {})",
             header_in.payload_bytes, kInlineBytes);
  progress();
  protocol::Header header = header_in;
  protocol::checksum_in_header(header, payload);
  const std::size_t frame = protocol::kHeaderSize + header.payload_bytes;
  const std::size_t record = kRecordHead + padded(frame);
  if (batch_ && batch_bytes_ + record > kChunkBytes) ship();
  if (!batch_) {
    wait_below(kMaxPendingBytes - kChunkBytes, std::chrono::steady_clock::time_point::max());
    batch_ = chunk_pool().take();
    batch_bytes_ = 0;
  }
  std::byte* out = batch_.get() + batch_bytes_;
  const auto length = static_cast<std::uint32_t>(frame);
  const std::uint32_t zero = 0;
  std::memcpy(out, &length, 4);
  std::memcpy(out + 4, &zero, 4);
  protocol::encode_header(header, out + kRecordHead);
  if (header.payload_bytes) std::memcpy(out + kRecordHead + protocol::kHeaderSize, payload, header.payload_bytes);
  std::memset(out + kRecordHead + frame, 0, padded(frame) - frame);
  batch_bytes_ += record;
}

void MpiTraceCopies::ship() {
  if (!batch_) return;
  MPI_Request request;
  MPI_Isend(batch_.get(), static_cast<int>(batch_bytes_), MPI_BYTE, 0, kBatchTag, coupler_, &request);
  pending_.add(request, std::shared_ptr<const void>(std::move(batch_)), batch_bytes_);
  batch_.reset();
  batch_bytes_ = 0;
}

bool MpiTraceCopies::wait_below(std::size_t bytes, std::chrono::steady_clock::time_point deadline) {
  return wait_until(deadline, [&] {
    pending_.progress();
    return pending_.bytes() <= bytes;
  });
}

bool MpiTraceCopies::finish(std::chrono::milliseconds timeout) {
  ship();
  return wait_below(0, std::chrono::steady_clock::now() + timeout);
}

std::vector<Frame> split_trace_batch(const Frame& batch) {
  std::vector<Frame> frames;
  std::size_t at = 0;
  while (at < batch.size()) {
    std::uint32_t length = 0, zero = 0;
    if (batch.size() - at < kRecordHead)
      throw protocol::DecodeError(
          fmt::format("a trace batch of {} bytes ends inside a record head at byte {}", batch.size(), at));
    std::memcpy(&length, batch.data() + at, 4);
    std::memcpy(&zero, batch.data() + at + 4, 4);
    if (zero != 0 || length < protocol::kHeaderSize || padded(length) > batch.size() - at - kRecordHead)
      throw protocol::DecodeError(
          fmt::format("a trace batch of {} bytes has a malformed record at byte {} "
                      "(frame length {})",
                      batch.size(), at, length));
    frames.emplace_back(batch.owner(), batch.data() + at + kRecordHead, length);
    at += kRecordHead + padded(length);
  }
  return frames;
}

}  // namespace pfc::transport
