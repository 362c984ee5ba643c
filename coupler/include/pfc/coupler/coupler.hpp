#pragma once
// The coupler: accepts the participants (handshake), then walks the sync
// points of the coupling scheme, telling each participant when to advance,
// forwarding every data frame to the field's consumers as it arrives, tracing
// every message, and bounding every wait. Any failure stops everyone with one
// message naming who, at which sync point, and what the coupler was waiting for.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/transport/transport.hpp"

namespace pfc::trace {
class TraceWriter;
}

namespace pfc::coupler {

// Tells the coupler whether a participant's process has ended (for child processes
// of `pfc run`). Returns a description such as "was killed by signal 9 (SIGKILL)".
using LivenessCheck = std::function<std::optional<std::string>(int participant)>;

struct Progress {
  std::uint64_t windows_done = 0;
  std::uint64_t windows_total = 0;
  double time = 0;           // simulated [s]
  double end_time = 0;       // [s]
  double wall_seconds = 0;
  std::uint64_t bytes_forwarded = 0;
};
using ProgressCallback = std::function<void(const Progress&)>;

struct RunSummary {
  std::uint64_t windows = 0;
  double wall_seconds = 0;
  std::uint64_t messages = 0;
  std::uint64_t bytes_forwarded = 0;
  std::vector<std::uint64_t> bytes_per_field;  // by field id
};

class Coupler {
 public:
  Coupler(const CaseConfig& config, transport::HubTransport& hub, trace::TraceWriter* trace = nullptr,
          LivenessCheck alive = {}, ProgressCallback progress = {});
  // Runs the whole case. Throws pfc::UserError (after telling every participant)
  // when anything fails.
  RunSummary run();

 private:
  struct State;
  const CaseConfig& config_;
  transport::HubTransport& hub_;
  trace::TraceWriter* trace_;
  LivenessCheck alive_;
  ProgressCallback progress_;
};

}  // namespace pfc::coupler
