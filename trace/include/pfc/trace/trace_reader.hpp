#pragma once
// Reads a trace written by TraceWriter (also one whose writer crashed after a flush).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "pfc/protocol/header.hpp"
#include "pfc/trace/trace_writer.hpp"

namespace pfc::trace {

class TraceReader {
 public:
  explicit TraceReader(const std::string& path);  // throws pfc::UserError naming the path
  ~TraceReader();
  TraceReader(const TraceReader&) = delete;
  TraceReader& operator=(const TraceReader&) = delete;

  const TraceMetadata& metadata() const;
  std::size_t size() const;  // number of messages
  const protocol::Header& header(std::size_t i) const;
  std::vector<std::byte> payload(std::size_t i) const;  // bytes of message i

  // Human-readable summary (what `pfc trace list` prints): case, participants,
  // fields, message counts per kind and per field, sync-point range, bytes.
  std::string summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace pfc::trace
