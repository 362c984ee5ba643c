#pragma once
// Compares what a replayed participant receives with what the trace recorded
// for the same field and window: did the other programs, fed the recorded
// data, produce the recorded answers? Bitwise equality, and for f64 arrays the
// largest absolute difference and where it is. One CSV row per comparison.
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "pfc/client/participant.hpp"
#include "recorded_run.hpp"

namespace pfc::replay {

struct FieldDeviation {
  std::uint64_t arrays = 0, bitwise_equal = 0, missing_in_trace = 0;
  double max_abs_difference = 0;
  std::uint64_t worst_window = 0, worst_element = 0;
  std::string first_difference;  // where the first unequal array differs, for the message of --require-identical
};

class ReceivedComparison {
 public:
  // `csv_path` empty: no per-window file. Throws pfc::UserError when it cannot be written.
  explicit ReceivedComparison(const std::string& csv_path);
  ~ReceivedComparison();
  ReceivedComparison(const ReceivedComparison&) = delete;
  ReceivedComparison& operator=(const ReceivedComparison&) = delete;

  // Compares `received` (field `field`, produced in window received.header->sync_point)
  // with the recording. Returns false when they differ.
  bool compare(const RecordedRun& run, const std::string& field, const client::FieldView& received);

  const std::map<std::string, FieldDeviation>& by_field() const { return by_field_; }
  std::string summary() const;  // one line per field

 private:
  std::FILE* csv_ = nullptr;
  std::map<std::string, FieldDeviation> by_field_;
};

}  // namespace pfc::replay
