#include "pfc/transport/buffer_pool.hpp"

#include "pfc/transport/frame.hpp"

namespace pfc::transport {

BufferPool::BufferPool(std::size_t block_bytes, std::size_t keep_blocks)
    : block_bytes_(block_bytes), keep_blocks_(keep_blocks) {}

BufferPool::~BufferPool() {
  for (std::byte* b : idle_) delete[] b;
}

std::shared_ptr<std::byte> BufferPool::take() {
  std::byte* block = nullptr;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!idle_.empty()) {
      block = idle_.back();
      idle_.pop_back();
    }
  }
  if (!block) block = new std::byte[block_bytes_];
  return std::shared_ptr<std::byte>(block, [this](std::byte* b) { give_back(b); });
}

void BufferPool::give_back(std::byte* block) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (idle_.size() < keep_blocks_) {
      idle_.push_back(block);
      return;
    }
  }
  delete[] block;
}

BufferPool& chunk_pool() {
  static BufferPool* pool = new BufferPool(kChunkBytes, 256);
  return *pool;
}

}  // namespace pfc::transport
