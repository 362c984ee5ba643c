#pragma once
// Records every message that crosses the coupler (header and payload) to an
// HDF5 file. The file is flushed at the end of each window (flush()), so a crash
// leaves it readable up to the last completed sync point. Layout: docs/trace-format.md.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pfc/protocol/header.hpp"

namespace pfc::trace {

struct TraceMetadata {
  std::string case_name;
  std::string case_hash;                  // 16 hex digits
  std::string case_text;                  // the case file's text, for replay and provenance
  std::vector<std::string> participants;  // index -> name (header sender/receiver)
  std::vector<std::string> fields;        // id -> name (header field)
  double window = 0;                      // [s]
};

class TraceWriter {
 public:
  // Creates (overwrites) the file. Throws pfc::UserError naming the path when it cannot.
  TraceWriter(const std::string& path, const TraceMetadata& metadata);
  ~TraceWriter();  // closes the file (flushing it)
  TraceWriter(const TraceWriter&) = delete;
  TraceWriter& operator=(const TraceWriter&) = delete;

  // One message: its header, then its payload in one or more pieces whose sizes
  // add up to header.payload_bytes, then end_message().
  void begin_message(const protocol::Header& header);
  void append_payload(const void* data, std::size_t bytes);
  void end_message();
  // Convenience: a message with a contiguous payload.
  void record(const protocol::Header& header, const void* payload);

  void flush();  // end of a window: everything recorded so far is on disk
  std::uint64_t messages() const;
  std::uint64_t payload_bytes() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pfc::trace
