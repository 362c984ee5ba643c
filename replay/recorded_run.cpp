#include "recorded_run.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <set>

#include "pfc/core/user_error.hpp"

namespace pfc::replay {

using protocol::MessageKind;

RecordedRun::RecordedRun(const std::string& trace_file, const std::string& participant)
    : trace_file_(trace_file), participant_(participant), reader_(trace_file) {
  const auto& meta = reader_.metadata();
  const auto it = std::find(meta.participants.begin(), meta.participants.end(), participant);
  if (it == meta.participants.end())
    throw UserError(
        fmt::format("the trace {} (case '{}') has no participant '{}'; it has [{}]: give one of them "
                    "with --participant",
                    trace_file, meta.case_name, participant, fmt::join(meta.participants, ", ")));
  const auto me = static_cast<std::uint16_t>(it - meta.participants.begin());
  std::set<std::uint64_t> acked;
  for (std::size_t i = 0; i < reader_.size(); ++i) {
    const protocol::Header& h = reader_.header(i);
    if (h.kind == MessageKind::ack && h.sender == me) acked.insert(h.sync_point);
    if (h.kind != MessageKind::data || h.field >= meta.fields.size()) continue;
    by_field_.emplace(std::make_pair(meta.fields[h.field], h.sync_point), i);
    if (h.sender == me) sent_[h.sync_point].push_back(i);
  }
  // Windows 0 .. k-1 all acknowledged: a trace cut short by a crash ends at its last complete window.
  while (acked.count(windows_)) ++windows_;
}

std::vector<std::string> RecordedRun::fields_sent() const {
  std::set<std::string> names;
  for (const auto& [window, messages] : sent_)
    for (std::size_t i : messages) names.insert(reader_.metadata().fields[reader_.header(i).field]);
  return {names.begin(), names.end()};
}

std::vector<RecordedMessage> RecordedRun::sent_in(std::uint64_t window) const {
  std::vector<RecordedMessage> out;
  const auto it = sent_.find(window);
  if (it == sent_.end()) return out;
  for (std::size_t i : it->second) {
    const protocol::Header& h = reader_.header(i);
    out.push_back({reader_.metadata().fields[h.field], h, reader_.payload(i)});
  }
  return out;
}

bool RecordedRun::recorded(const std::string& field, std::uint64_t window, RecordedMessage& out) const {
  const auto it = by_field_.find({field, window});
  if (it == by_field_.end()) return false;
  out.field = field;
  out.header = reader_.header(it->second);
  out.payload = reader_.payload(it->second);
  return true;
}

}  // namespace pfc::replay
