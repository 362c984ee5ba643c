#pragma once
// A participant's trace copies to the coupler over MPI, sent so that the
// participant never waits for the coupler (internal to the MPI transport).
//
// Why: over MPI's shared memory a send completes only once the receiver takes
// it (a rendezvous), or, for small eager frames, once the receiver has freed
// the sender's fragments. Either way a producer sending its copy straight to
// the coupler waited for the coupler to be scheduled, on two cores behind the
// two participants, which made small traced sync points several times slower
// than untraced ones (docs/benchmarks.md, section "Why the transports are built as they are").
// Instead, copies whose payload travels in the header's frame (<= kInlineBytes)
// are gathered into a **batch**, one MPI message of at most kChunkBytes with
// tag kBatchTag, shipped when full, before any other message to the coupler
// (acks go at least once per ms while a participant is busy) and when the
// participant starts to wait for data (MpiClient::receive). MPI matches one
// sender's messages in order, so the coupler has every copy before the ack
// that completes its window: a crash leaves the trace complete up to the last
// window every participant acknowledged, not beyond (copies still in a batch
// are lost when mpirun stops the job). The batch's send completes in the
// background (progress() on every transport call); the participant waits only
// when more than kMaxPendingBytes are still on their way. Larger copies go
// with the data's chunks (MpiClient::send_data).
//
// Batch layout (transport-internal, not a pfc message): records of a u32 frame
// length, a u32 0, then the frame (a pfc header with its payload), padded to
// 8 bytes. split_trace_batch() is the other end, in the coupler.
#include <mpi.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "mpi_pending_sends.hpp"
#include "pfc/protocol/header.hpp"
#include "pfc/transport/frame.hpp"

namespace pfc::transport {

inline constexpr int kBatchTag = 7002;

class MpiTraceCopies {
 public:
  static constexpr std::size_t kMaxPendingBytes = std::size_t{16} << 20;

  // `coupler`: the intercommunicator to the coupler (rank 0).
  explicit MpiTraceCopies(MPI_Comm coupler) : coupler_(coupler) {}

  // A copy of a data message of at most kInlineBytes; the header's receiver is the coupler.
  void add(const protocol::Header& header, const void* payload);
  // Sends the batch gathered so far (call before any other message to the coupler).
  void ship();
  void progress() { pending_.progress(); }
  // Ships and waits until MPI has every copy (before the communicator goes);
  // false when the coupler did not take them within `timeout`.
  bool finish(std::chrono::milliseconds timeout);

 private:
  // Completes sends until at most `bytes` are pending; false at `deadline`.
  bool wait_below(std::size_t bytes, std::chrono::steady_clock::time_point deadline);

  MPI_Comm coupler_;
  std::shared_ptr<std::byte> batch_;  // a pooled kChunkBytes buffer, or null
  std::size_t batch_bytes_ = 0;
  MpiPendingSends pending_;
};

// The frames of a batch, sharing its bytes. Throws protocol::DecodeError when
// the records do not add up to the batch.
std::vector<Frame> split_trace_batch(const Frame& batch);

}  // namespace pfc::transport
