#pragma once
// Stops a run whose fluid solution has diverged but stayed finite.
//
//   PIMPLE { maxContinuityError 1e-3; }     (optional; this is the default)
//
// A step's continuity error (OpenFOAM's "sum local", dt sum|ddt(eps) + div(phi)| V
// / sum V: the volume of gas made or lost in the step, as a fraction of the mesh's)
// is round-off on a converged step: at most about 1e-10 in this project's cases,
// Courant numbers of 50 under a squeezed body included. A diverging pressure-velocity
// coupling runs its fields up by orders of magnitude per step, and its continuity
// error with them, without a NaN for many steps: without this check the run ends
// normally with nonsense in every field. Above maxContinuityError the step stops
// the run with a user error naming the sync point and what to change.
//
// Plain C++ (no OpenFOAM types): the rule and its input error read on their own.
#include <string>

namespace pfc::fluid {

class DivergenceGuard {
 public:
  static constexpr double kDefaultMaxContinuityError = 1e-3;

  // `max_continuity_error` from fvSolution's PIMPLE dictionary (the default when
  // not given); throws a UserError naming `file` and the key unless it is above 0.
  DivergenceGuard(double max_continuity_error, const std::string& file);

  // Throws a UserError when a step of sync point `sync_point` (at time `t` [s])
  // had `continuity_error` above the limit; `max_courant` is the step's largest
  // Courant number, reported with it.
  void check(double continuity_error, double max_courant, long sync_point, double t) const;

  double max_continuity_error() const { return max_; }

 private:
  double max_ = kDefaultMaxContinuityError;
  std::string file_;
};

}  // namespace pfc::fluid
