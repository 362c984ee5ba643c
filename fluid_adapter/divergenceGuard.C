#include "divergenceGuard.H"

#include <fmt/format.h>

#include "pfc/core/user_error.hpp"

namespace pfc::fluid {

DivergenceGuard::DivergenceGuard(const double max_continuity_error, const std::string& file)
    : max_(max_continuity_error), file_(file) {
  if (!(max_continuity_error > 0))
    throw UserError(fmt::format("{}: PIMPLE maxContinuityError {:g} must be above 0: it is the continuity error "
                                "per step above which the solution counts as diverged; leave it out for {:g}",
                                file, max_continuity_error, kDefaultMaxContinuityError));
}

void DivergenceGuard::check(const double continuity_error, const double max_courant, const long sync_point,
                            const double t) const {
  // Not (error <= max): a NaN stops the run too.
  if (continuity_error <= max_) return;
  throw UserError(fmt::format(
      "the fluid's solution diverged at sync point {} (t = {:.6g} s): a step's continuity error reached {:.3g}, "
      "above maxContinuityError {:g} (a converged step stays near round-off), at a largest Courant number of "
      "{:.3g}; postProcessing/pfc/monitors.csv has the windows before (continuity_error, max_courant, "
      "p_corrector_residual): raise nCorrectors (or maxCorrectors) in {}, or shorten the window",
      sync_point, t, continuity_error, max_, max_courant, file_));
}

}  // namespace pfc::fluid
