#include "pfc/trace/trace_recorder.hpp"

#include <spdlog/spdlog.h>

#include <chrono>

#include "pfc/trace/trace_writer.hpp"

namespace pfc::trace {

TraceRecorder::TraceRecorder(TraceWriter& writer, std::size_t max_queued_bytes)
    : writer_(writer), max_queued_bytes_(max_queued_bytes), thread_([this] { work(); }) {}

TraceRecorder::~TraceRecorder() {
  flush();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  changed_.notify_all();
  thread_.join();
  if (failure_) {
    try {
      std::rethrow_exception(failure_);
    } catch (const std::exception& e) {
      spdlog::error("{}", e.what());
    }
  }
}

void TraceRecorder::record(const protocol::Header& header, std::vector<transport::Frame> payload) {
  push(Item{false, header, std::move(payload)}, header.payload_bytes);
}

void TraceRecorder::record(const protocol::Header& header, const void* payload) {
  std::vector<transport::Frame> frames;
  if (header.payload_bytes) frames.push_back(transport::Frame::copy_of(payload, header.payload_bytes));
  record(header, std::move(frames));
}

void TraceRecorder::flush() { push(Item{true, {}, {}}, 0); }

void TraceRecorder::push(Item item, std::size_t bytes) {
  std::unique_lock<std::mutex> lock(mutex_);
  // One message larger than the bound still goes in once the queue is empty.
  changed_.wait(lock, [&] { return queued_bytes_ == 0 || queued_bytes_ + bytes <= max_queued_bytes_; });
  if (item.flush) ++queued_flushes_;
  queue_.push_back(std::move(item));
  queued_bytes_ += bytes;
  lock.unlock();
  changed_.notify_all();
}

void TraceRecorder::drain() {
  flush();
  std::unique_lock<std::mutex> lock(mutex_);
  changed_.wait(lock, [&] { return queue_.empty() && !busy_; });
  if (failure_) std::rethrow_exception(failure_);
}

void TraceRecorder::check() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (failure_) std::rethrow_exception(failure_);
}

void TraceRecorder::work() {
  using Clock = std::chrono::steady_clock;
  std::unique_lock<std::mutex> lock(mutex_);
  bool dirty = false;  // written since the last flush
  auto last_flush = Clock::now();
  // Runs one item (or an idle flush) without the lock. After a failure the
  // writer is not touched again; the items are dropped.
  auto run = [&](Item& item) {
    busy_ = true;
    lock.unlock();
    if (!failure_) {
      try {
        if (item.flush) {
          writer_.flush();
        } else {
          writer_.begin_message(item.header);
          for (const auto& f : item.payload) writer_.append_payload(f.data(), f.size());
          writer_.end_message();
        }
      } catch (...) {
        std::lock_guard<std::mutex> guard(mutex_);
        failure_ = std::current_exception();
      }
    }
    if (item.flush) {
      dirty = false;
      last_flush = Clock::now();
    } else {
      dirty = true;
    }
    const std::size_t bytes = item.flush ? 0 : item.header.payload_bytes;
    item.payload.clear();  // the frames' memory goes back before the coupler is told
    lock.lock();
    queued_bytes_ -= bytes;
    busy_ = false;
    changed_.notify_all();
  };
  for (;;) {
    if (queue_.empty()) {
      if (stop_) return;
      if (!dirty) {
        changed_.wait(lock, [&] { return stop_ || !queue_.empty(); });
        continue;
      }
      // Idle with unflushed messages: flush within kIdleFlush, so that what the
      // coupler has received is on disk even if it is killed before the window ends.
      if (!changed_.wait_until(lock, last_flush + kIdleFlush, [&] { return stop_ || !queue_.empty(); })) {
        Item flush{true, {}, {}};
        run(flush);
      }
      continue;
    }
    Item item = std::move(queue_.front());
    queue_.pop_front();
    if (item.flush && --queued_flushes_ > 0) continue;  // a later flush is queued: it covers this one
    run(item);
  }
}

}  // namespace pfc::trace
