#pragma once
// Reused chunk buffers. A fresh 1 MiB buffer per chunk costs 256 page faults:
// glibc hands blocks of that size back to the kernel when they are freed, so
// every new one is faulted in again (docs/benchmarks.md, section "glibc malloc
// and 1 MiB frames"). Buffers taken from the pool go back to it when the
// last reference drops (on any thread: ZeroMQ's I/O thread frees sent frames),
// and the pool keeps up to a bounded number of them for reuse.
#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace pfc::transport {

class BufferPool {
 public:
  // Buffers of `block_bytes`; at most `keep_blocks` idle ones are kept.
  BufferPool(std::size_t block_bytes, std::size_t keep_blocks);
  ~BufferPool();
  BufferPool(const BufferPool&) = delete;
  BufferPool& operator=(const BufferPool&) = delete;

  // A buffer of block_bytes() bytes (contents undefined), returned to the pool
  // when the last copy of the pointer is gone.
  std::shared_ptr<std::byte> take();
  std::size_t block_bytes() const { return block_bytes_; }

 private:
  void give_back(std::byte* block);

  const std::size_t block_bytes_;
  const std::size_t keep_blocks_;
  std::mutex mutex_;
  std::vector<std::byte*> idle_;
};

// The process's pool of kChunkBytes buffers (256 MiB of idle buffers at most).
// Never destroyed: frames released during exit (ZeroMQ's I/O thread) still find it.
BufferPool& chunk_pool();

}  // namespace pfc::transport
