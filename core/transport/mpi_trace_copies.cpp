#include "mpi_trace_copies.hpp"

#include <fmt/format.h>

#include <algorithm>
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
    wait_below(kMaxPendingBytes - kChunkBytes);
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
  const std::byte* data = batch_.get();
  post(std::shared_ptr<const void>(batch_, data), data, batch_bytes_, kBatchTag);
  batch_.reset();
  batch_bytes_ = 0;
}

void MpiTraceCopies::post(std::shared_ptr<const void> owner, const std::byte* data, std::size_t bytes, int tag) {
  MPI_Request request;
  MPI_Isend(const_cast<std::byte*>(data), static_cast<int>(bytes), MPI_BYTE, 0, tag, coupler_, &request);
  pending_.add(request, std::move(owner), bytes);
}

void MpiTraceCopies::wait_below(std::size_t bytes) {
  Backoff backoff;
  for (;;) {
    pending_.progress();
    if (pending_.bytes() <= bytes) return;
    backoff.idle();
  }
}

bool MpiTraceCopies::finish(std::chrono::milliseconds timeout) {
  ship();
  return wait_until(std::chrono::steady_clock::now() + timeout, [&] {
    pending_.progress();
    return pending_.empty();
  });
}

std::vector<Frame> split_trace_batch(const Frame& batch) {
  std::vector<Frame> frames;
  std::size_t at = 0;
  while (at < batch.size()) {
    std::uint32_t length = 0, zero = 0;
    if (batch.size() - at < kRecordHead)
      throw protocol::DecodeError(fmt::format("a trace batch of {} bytes ends inside a record head at byte {}",
                                              batch.size(), at));
    std::memcpy(&length, batch.data() + at, 4);
    std::memcpy(&zero, batch.data() + at + 4, 4);
    if (zero != 0 || length < protocol::kHeaderSize || padded(length) > batch.size() - at - kRecordHead)
      throw protocol::DecodeError(fmt::format("a trace batch of {} bytes has a malformed record at byte {} "
                                              "(frame length {})", batch.size(), at, length));
    frames.emplace_back(batch.owner(), batch.data() + at + kRecordHead, length);
    at += kRecordHead + padded(length);
  }
  return frames;
}

}  // namespace pfc::transport
