#pragma once
// The coupler: accepts the participants (handshake, with each participant's
// schedule and its peers' data endpoints), then follows the sync points of the
// coupling scheme through the participants' acks while the data goes straight
// from producers to consumers (docs/architecture.md); it sends an advance only
// to a step that waits for no data, traces every message (the producers send
// it copies), and bounds every wait. Any failure stops everyone with one
// message naming who, at which sync point, and what the coupler was waiting for.
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/coupler/progress_display.hpp"  // Progress
#include "pfc/transport/transport.hpp"

namespace pfc::trace {
class TraceWriter;
}

namespace pfc::coupler {

// Tells the coupler whether a participant's process has ended (for child processes
// of `pfc run`). Returns a description such as "was killed by signal 9 (SIGKILL)".
using LivenessCheck = std::function<std::optional<std::string>(int participant)>;

using ProgressCallback = std::function<void(const Progress&)>;

struct RunSummary {
  std::uint64_t windows = 0;
  double wall_seconds = 0;
  std::uint64_t messages = 0;
  // Field payload bytes that went from producers to consumers (each consumer
  // counted), as the producers' acks report them; none passes the coupler.
  std::uint64_t bytes_exchanged = 0;
  std::vector<std::uint64_t> bytes_per_field;  // by field id
  std::vector<std::string> end_reports;        // by participant: the payload of its bye (protocol/end_report.hpp)
};

class Coupler {
 public:
  Coupler(const CaseConfig& config, transport::HubTransport& hub, trace::TraceWriter* trace = nullptr,
          LivenessCheck alive = {}, ProgressCallback progress = {});
  // Runs the whole case. Throws pfc::UserError (after telling every participant)
  // when anything fails.
  RunSummary run();
  // A signal number set asynchronously (a SIGTERM handler) to stop the run: the
  // coupler records what has arrived, flushes the trace and fails naming the
  // signal. A job launcher (the MPI transport's, for one) sends SIGTERM to the
  // coupler when another process of the job ended, and SIGKILL only after a
  // grace period.
  void stop_on(const std::atomic<int>* signal) { stop_signal_ = signal; }

 private:
  struct State;
  const CaseConfig& config_;
  transport::HubTransport& hub_;
  trace::TraceWriter* trace_;
  LivenessCheck alive_;
  ProgressCallback progress_;
  const std::atomic<int>* stop_signal_ = nullptr;
};

}  // namespace pfc::coupler
