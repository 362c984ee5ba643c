#pragma once
// Hashes a large payload's chunks on a thread of its own while the receiving
// thread takes in the next chunks. Over MPI's shared memory the receiver does
// the copying and the sender's core is idle meanwhile: hashed in series with
// the copies, the check dominated a large exchange (docs/benchmarks.md,
// section "Reading the figures", large arrays); on the worker it overlaps them.
//
// Use (MessageAssembler): `start()` a hash when a large message's header is
// in, `add()` each chunk once it is in place, `digest()` after the last one
// (waits for the worker). The bytes given to add() must stay valid until
// digest() or `abandon()` returned.
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include "pfc/protocol/codec.hpp"

namespace pfc::transport {

// Payloads of at least this many bytes are hashed on the worker; a smaller one
// is hashed faster in place than handed over.
inline constexpr std::size_t kBackgroundHashBytes = std::size_t{4} << 20;

class HashWorker {
 public:
  struct Job;  // one message's streamed hash

  HashWorker() = default;
  ~HashWorker();  // finishes what is queued, then stops the thread
  HashWorker(const HashWorker&) = delete;
  HashWorker& operator=(const HashWorker&) = delete;

  std::shared_ptr<Job> start();
  void add(const std::shared_ptr<Job>& job, const void* data, std::size_t bytes);
  std::uint64_t digest(const std::shared_ptr<Job>& job);                // blocks until the job's chunks are hashed
  void abandon(const std::shared_ptr<Job>& job) { (void)digest(job); }  // a message given up: wait, drop

 private:
  struct Chunk {
    std::shared_ptr<Job> job;
    const void* data;
    std::size_t bytes;
  };
  void run();

  std::mutex mutex_;
  std::condition_variable work_;  // worker: a chunk is queued, or stop
  std::condition_variable done_;  // digest(): a chunk was hashed
  std::deque<Chunk> queue_;
  bool stop_ = false;
  std::thread thread_;  // started by the first start()
};

}  // namespace pfc::transport
