#pragma once
// Records messages to a TraceWriter on a thread of its own, so that writing the
// trace is off the coupler's loop (and off the sync points' critical path). The
// coupler hands over each message's frames (shared, not copied) through a queue
// bounded in bytes: when the trace cannot keep up, record() waits, so a slow
// disk slows the run instead of filling the memory. flush() is queued like a
// message: the file is flushed once everything recorded before it is written
// (the coupler queues one per window). A flush with a later one already queued
// behind it is skipped: the thread is behind, the later flush comes soon and
// covers the same messages, and flushing every window of a backlog (~20 us of
// HDF5 metadata each) would keep it behind at high window rates (tens of
// thousands of small windows per second). The thread also flushes on its own when
// it has been idle with unflushed messages for kIdleFlush: the participants
// run ahead of the coupler's windows, and whatever the coupler has received
// should be on disk if it is killed (mpirun stops the whole job when one
// process dies). A crash leaves the trace readable up to the last flush.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "pfc/protocol/header.hpp"
#include "pfc/transport/frame.hpp"

namespace pfc::trace {

class TraceWriter;

class TraceRecorder {
 public:
  static constexpr std::chrono::milliseconds kIdleFlush{1};

  explicit TraceRecorder(TraceWriter& writer, std::size_t max_queued_bytes = std::size_t{512} << 20);
  ~TraceRecorder();  // writes and flushes what is queued, then stops the thread
  TraceRecorder(const TraceRecorder&) = delete;
  TraceRecorder& operator=(const TraceRecorder&) = delete;

  // One message; its payload in frames whose sizes add up to header.payload_bytes.
  void record(const protocol::Header& header, std::vector<transport::Frame> payload);
  void record(const protocol::Header& header, const void* payload);  // copies the payload
  void flush();
  // Waits until everything queued is written and flushed. Both drain() and
  // check() rethrow the writer's failure (a UserError naming the file), if any.
  void drain();
  void check();

 private:
  struct Item {
    bool flush = false;
    protocol::Header header;
    std::vector<transport::Frame> payload;
  };
  void push(Item item, std::size_t bytes);
  void work();

  TraceWriter& writer_;
  const std::size_t max_queued_bytes_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Item> queue_;
  std::size_t queued_flushes_ = 0;  // flush items in queue_
  std::size_t queued_bytes_ = 0;
  bool busy_ = false;  // the thread holds an item it took from the queue
  bool stop_ = false;
  std::exception_ptr failure_;
  std::thread thread_;
};

}  // namespace pfc::trace
