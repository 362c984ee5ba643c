#include "blowup_guard.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::dem {
namespace {
using protocol::fields::ParticleState;
}

double BlowupGuard::default_max_speed(const Liggghts::Box& box, double window) {
  double extent = 0;
  for (int d = 0; d < 3; ++d) extent = std::max(extent, box.hi[d] - box.lo[d]);
  return extent / window;
}

BlowupGuard::BlowupGuard(Context context, double max_speed)
    : context_(std::move(context)),
      max_speed_(max_speed > 0 ? max_speed : default_max_speed(context_.box, context_.window)) {}

void BlowupGuard::check(const StateRows& state, std::uint64_t sync_point, double time) {
  double fastest = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < state.rows; ++i) {
    const double* r = state.row(i);
    const double speed = std::hypot(r[ParticleState::vx], r[ParticleState::vy], r[ParticleState::vz]);
    if (speed > fastest) {
      fastest = speed;
      at = i;
    }
  }
  fastest_ = std::max(fastest_, fastest);
  const double before = fastest_last_;
  fastest_last_ = fastest;
  if (fastest <= max_speed_) return;
  const double* r = state.row(at);
  const bool explicit_drag = context_.coupling == "explicit";
  throw UserError(fmt::format(
      "participant '{}': unstable coupling at sync point {} (end of the window t = {:.9g} to {:.9g} s): particle tag "
      "{} moves at {:.6g} m/s (v = {:.6g}, {:.6g}, {:.6g} m/s at x, y, z = {:.6g}, {:.6g}, {:.6g} m), above the "
      "limit of {:.6g} m/s{}; the fastest particle of the window before moved at {:.6g} m/s. Likely cause: {}. If "
      "such speeds are real in this case, raise the limit with `--max-speed` in the args of participant '{}' in the "
      "case file",
      context_.participant, sync_point, time, time + context_.window, static_cast<long long>(r[ParticleState::tag]),
      fastest, r[ParticleState::vx], r[ParticleState::vy], r[ParticleState::vz], r[ParticleState::x],
      r[ParticleState::y], r[ParticleState::z], max_speed_,
      max_speed_ == default_max_speed(context_.box, context_.window)
          ? fmt::format(" (the default: the DEM box's largest extent per coupling window of {:.6g} s)", context_.window)
          : std::string(" (--max-speed)"),
      before,
      explicit_drag
          ? "explicit drag over a window longer than twice the particles' relaxation time (each window then "
            "overshoots the fluid velocity more than the last): use implicit coupling (`coupling implicit` in the "
            "fluid's couplingProperties, `--coupling implicit` here) or a shorter window; or a DEM timestep too long "
            "for the contact stiffness"
          : fmt::format("a DEM timestep ({:.6g} s) too long for the contact stiffness, or forces from the fluid that "
                        "grow without bound (check the fluid participant's log)",
                        context_.dem_timestep),
      context_.participant));
}

void BlowupGuard::add_to(protocol::EndReport& report) const {
  report.counters.emplace_back("largest particle speed [m/s]", fastest_);
  report.counters.emplace_back("limit (--max-speed)", max_speed_);
}

}  // namespace pfc::dem
