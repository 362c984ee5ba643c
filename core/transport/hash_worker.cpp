#include "pfc/transport/hash_worker.hpp"

namespace pfc::transport {

struct HashWorker::Job {
  protocol::PayloadHasher hasher;
  std::size_t pending = 0;  // chunks queued and not yet hashed (guarded by the worker's mutex)
};

HashWorker::~HashWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  work_.notify_one();
  if (thread_.joinable()) thread_.join();
}

std::shared_ptr<HashWorker::Job> HashWorker::start() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!thread_.joinable()) thread_ = std::thread([this] { run(); });
  return std::make_shared<Job>();
}

void HashWorker::add(const std::shared_ptr<Job>& job, const void* data, std::size_t bytes) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    ++job->pending;
    queue_.push_back({job, data, bytes});
  }
  work_.notify_one();
}

std::uint64_t HashWorker::digest(const std::shared_ptr<Job>& job) {
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return job->pending == 0; });
  return job->hasher.digest();
}

void HashWorker::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    work_.wait(lock, [&] { return stop_ || !queue_.empty(); });
    if (queue_.empty()) return;  // stop_, nothing left
    Chunk chunk = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    chunk.job->hasher.update(chunk.data, chunk.bytes);  // chunks of one job are queued, and hashed, in order
    lock.lock();
    --chunk.job->pending;
    done_.notify_all();
  }
}

}  // namespace pfc::transport
