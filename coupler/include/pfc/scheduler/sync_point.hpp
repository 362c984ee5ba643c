#pragma once
// What happens at one sync point (one coupling window): which participant
// advances in which order, what it has received before it starts, and which
// fields it sends to whom when done. Derived from the case file by a
// CouplingScheme; the coupler executes it and checks that it is followed.
#include <cstdint>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"

namespace pfc::scheduler {

struct Delivery {
  std::uint32_t field = 0;
  int from = -1;        // producer (participant index)
  std::vector<int> to;  // consumers
};

struct Received {
  std::uint32_t field = 0;
  std::int64_t produced_in = -1;  // window whose value the participant gets; -1: none yet
};

struct Step {
  int participant = -1;           // advances this window
  std::vector<Received> inputs;   // fields it needs, with the window they come from
  std::vector<Delivery> outputs;  // fields it must send before its ack
};

struct SyncPoint {
  std::uint64_t index = 0;  // window number, from 0
  double time = 0;          // window start [s]
  std::vector<Step> steps;  // in execution order; steps of one group run in parallel (later schemes)
};

// Human-readable schedule of the first windows (pfc check --dry-run).
std::string describe(const CaseConfig& config, const std::vector<SyncPoint>& sync_points);

}  // namespace pfc::scheduler
