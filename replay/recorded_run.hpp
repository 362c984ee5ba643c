#pragma once
// What one participant sent in a recorded run, window by window, and what the
// others sent it: an index over a pfc trace (docs/trace-format.md) for
// pfc-replay. Payloads stay in the file until asked for.
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "pfc/protocol/header.hpp"
#include "pfc/trace/trace_reader.hpp"

namespace pfc::replay {

struct RecordedMessage {
  std::string field;               // field name
  protocol::Header header;         // as the sender wrote it
  std::vector<std::byte> payload;  // empty until RecordedRun::load()
};

class RecordedRun {
 public:
  // Opens the trace and indexes the data messages and acks of `participant`.
  // Throws pfc::UserError when the trace cannot be read or does not know the participant.
  RecordedRun(const std::string& trace_file, const std::string& participant);

  const std::string& trace_file() const { return trace_file_; }
  const std::string& participant() const { return participant_; }
  double window() const { return reader_.metadata().window; }
  // Windows the participant completed (acknowledged) in the recorded run: 0 .. windows()-1.
  std::uint64_t windows() const { return windows_; }
  // Fields the participant sent at least once.
  std::vector<std::string> fields_sent() const;

  // The data messages the participant sent in `window`, in recording order, with
  // their payloads read from the file.
  std::vector<RecordedMessage> sent_in(std::uint64_t window) const;
  // The bytes of `field` as recorded for `window` (whoever sent it); false when the
  // trace has no such message.
  bool recorded(const std::string& field, std::uint64_t window, RecordedMessage& out) const;

 private:
  std::string trace_file_, participant_;
  trace::TraceReader reader_;
  std::uint64_t windows_ = 0;
  std::map<std::uint64_t, std::vector<std::size_t>> sent_;                 // window -> message indices
  std::map<std::pair<std::string, std::uint64_t>, std::size_t> by_field_;  // (field, window) -> first message
};

}  // namespace pfc::replay
