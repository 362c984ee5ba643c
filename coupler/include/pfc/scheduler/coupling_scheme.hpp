#pragma once
// A coupling scheme is a named strategy that turns the case into the sequence of
// sync points. Schemes are selected by name (scheme.type in the case file) from
// a registry; "serial_staggered" exists now, parallel and implicit ones slot in
// by adding one file that registers itself in coupling_scheme_registry.cpp.
#include <memory>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/scheduler/sync_point.hpp"

namespace pfc::scheduler {

class CouplingScheme {
 public:
  virtual ~CouplingScheme() = default;
  virtual std::string name() const = 0;
  // The sync point of window `k` (0 <= k < config.num_windows).
  virtual SyncPoint sync_point(std::uint64_t k) const = 0;
};

struct CouplingSchemeFactory {
  std::string name;
  std::string description;
  std::unique_ptr<CouplingScheme> (*make)(const CaseConfig&);
};

// Throws pfc::UserError listing the known schemes when the case names an unknown one.
std::unique_ptr<CouplingScheme> make_coupling_scheme(const CaseConfig& config);
std::vector<std::string> coupling_scheme_names();

}  // namespace pfc::scheduler
