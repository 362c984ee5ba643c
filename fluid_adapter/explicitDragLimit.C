#include "explicitDragLimit.H"

#include <fmt/format.h>

#include <cmath>

#include "particleCoupling.H"
#include "pfc/core/user_error.hpp"

namespace pfc::fluid {
namespace {
constexpr double kPi = 3.14159265358979323846;
}

std::string ExplicitDragLimit::check(const ParticleSet& particles, const std::vector<double>& ksl,
                                     std::uint64_t sync_point, double time) {
  double ratio = 0, mass_at = 0;
  std::size_t at = 0;
  for (std::size_t i = 0; i < particles.size() && i < ksl.size(); ++i) {
    const double r = particles.r[i];
    const double mass = particles.density[i] * 4.0 / 3.0 * kPi * r * r * r;
    if (!(mass > 0) || !(ksl[i] > 0)) continue;
    const double ri = ksl[i] * context_.window / mass;
    if (ri > ratio) {
      ratio = ri;
      at = i;
      mass_at = mass;
    }
  }
  if (ratio <= largest_) return {};
  largest_ = ratio;
  if (!context_.explicit_coupling || ratio <= kAccuracyLimit) return {};

  const double tau = mass_at / ksl[at];
  const std::string particle = fmt::format(
      "particle tag {:.0f} (d = {:.6g} m, density {:.6g} kg/m3, mass {:.6g} kg) has the drag coefficient Ksl = "
      "{:.6g} N s/m (drag law {}), a drag relaxation time tau_p = m_p / Ksl = {:.6g} s, and the coupling window "
      "{:.6g} s is {:.4g} times that (Ksl * window / m_p)",
      particles.tag[at], 2 * particles.r[at], particles.density[at], mass_at, ksl[at], context_.drag_law, tau,
      context_.window, ratio);
  const std::string implicit_fix = fmt::format(
      "`coupling implicit;` in {} (and `--coupling implicit` for pfc-liggghts, particle_drag_implicit in the fluid's "
      "offers and the DEM's needs in the case file: docs/dem-adapter.md)",
      context_.properties_file);
  if (ratio > kStabilityLimit)
    throw UserError(fmt::format(
        "participant '{}': explicit drag beyond its stability limit at sync point {} (t = {:.9g} s): {}. With "
        "`coupling explicit` the DEM applies the drag of the window's start for the whole window (forward Euler "
        "over the window), which multiplies the particle's slip by 1 - {:.4g} = {:.4g} per window: unstable beyond "
        "{:g} (the particle is thrown further each window until it leaves the DEM box), inaccurate beyond {:g}. The "
        "run stops before these forces are sent. Fix: {}, or a coupling window below {:.6g} s ({:g} tau_p; below "
        "{:.6g} s, {:g} tau_p, for accurate transients): time.window in the case file, with the participants' dt",
        context_.participant, sync_point, time, particle, ratio, 1 - ratio, kStabilityLimit, kAccuracyLimit,
        implicit_fix, kStabilityLimit * tau, kStabilityLimit, kAccuracyLimit * tau, kAccuracyLimit));
  if (warned_) return {};
  warned_ = true;
  warning_ = fmt::format(
      "explicit drag beyond its accuracy limit from sync point {} (t = {:.9g} s): {}; forward Euler over the "
      "window is stable up to {:g} but its transients are off by more than 18 % per window beyond {:g} (terminal "
      "velocities stay right). For accurate transients: {}, or a window below {:.6g} s",
      sync_point, time, particle, kStabilityLimit, kAccuracyLimit, implicit_fix, kAccuracyLimit * tau);
  return fmt::format("participant '{}': {}", context_.participant, warning_);
}

void ExplicitDragLimit::add_to(protocol::EndReport& report) const {
  report.counters.emplace_back(context_.explicit_coupling ? "largest window / tau_p (explicit drag: stable below 2, "
                                                            "accurate below 0.5)"
                                                          : "largest window / tau_p (implicit drag: no limit)",
                               largest_);
  if (!warning_.empty()) report.notes.push_back(warning_);
}

}  // namespace pfc::fluid
