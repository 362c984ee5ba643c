#include "pfc/rigidbody/instability_guard.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pfc/core/user_error.hpp"

namespace pfc::rigidbody {

namespace {
// Growth per window that counts as growing: noise around a steady state does
// not grow by 5% six windows in a row with alternating sign.
constexpr double kGrowth = 1.05;
constexpr const char* kFixes =
    "the explicit (serial staggered) exchange of the fluid force is unstable when the fluid's added mass is "
    "large against the body's (docs/rigidbody-service.md, \"Instability guard\"): use a denser body "
    "(body.density); a shorter coupling window does not remove this instability, and pfc has no iterated "
    "fluid-body coupling yet";
}  // namespace

void InstabilityGuard::check(std::uint64_t sync_point, const Vector3d& a) {
  const double magnitude = a.norm();
  if (!std::isfinite(magnitude) || magnitude > settings_.max_acceleration)
    throw UserError(
        fmt::format("sync point {}: the body's acceleration from the received forces is {:g} m/s2, above "
                    "guard.max_acceleration = {:g} m/s2: {}",
                    sync_point, magnitude, settings_.max_acceleration, kFixes));
  const double floor = 1e-3 * settings_.max_acceleration;
  if (previous_ && magnitude > floor && a.dot(*previous_) < 0 && magnitude > kGrowth * previous_->norm())
    ++flips_;
  else
    flips_ = 0;
  previous_ = a;
  if (settings_.oscillation_windows > 0 && flips_ >= settings_.oscillation_windows)
    throw UserError(fmt::format(
        "sync point {}: the body's acceleration from the received forces (now {:g} m/s2) has changed sign with "
        "a growing magnitude {} windows in a row (guard.oscillation_windows): the coupling is going unstable; {}",
        sync_point, magnitude, flips_, kFixes));
}

}  // namespace pfc::rigidbody
