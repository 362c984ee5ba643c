#pragma once
// The stability and accuracy limits of explicit drag coupling. With `coupling
// explicit` the DEM applies, for a whole coupling window, the drag the fluid
// computed from the particle velocity at the window's start: for the slip
// velocity s of a particle of drag relaxation time tau_p = m_p / Ksl this is
// forward Euler over the window h, s_{k+1} = (1 - h/tau_p) s_k, against the exact
// exp(-h/tau_p). With r = Ksl h / m_p (the window's stiffness):
//   r > 2        |1 - r| > 1: the slip grows every window, the run blows up
//                (unstable: the run stops before the forces are sent);
//   1 < r <= 2   the slip changes sign every window (the particle overshoots the
//                fluid velocity): stable, but an oscillation that is not physical;
//   r > 0.5      the per-window decay 1 - r is off the exact exp(-r) by more than
//                18 % (0.5 % at r = 0.1, 2.3 % at 0.2, 100 % at 1).
// The accuracy limit is 0.5: beyond it transients are wrong by a fifth or more
// per window and the overshoot (r > 1) is only a factor 2 away. A terminal
// velocity (the fixed point) stays exact for any stable r, so between 0.5 and 2
// the run goes on with one warning. Implicit coupling (LIGGGHTS applies
// Ksl (uf - v) at every DEM step) has no such limit and is never refused.
//
// Plain C++ (no OpenFOAM types), so that its rules read on their own.
#include <cstdint>
#include <string>
#include <vector>

#include "pfc/protocol/end_report.hpp"

namespace pfc::fluid {

struct ParticleSet;

class ExplicitDragLimit {
 public:
  static constexpr double kStabilityLimit = 2.0;
  static constexpr double kAccuracyLimit = 0.5;

  struct Context {
    std::string participant;
    std::string properties_file;  // constant/couplingProperties, for the fix
    std::string drag_law;
    double window = 0;            // [s]
    bool explicit_coupling = true;
  };
  explicit ExplicitDragLimit(Context context) : context_(std::move(context)) {}

  // The window's stiffness Ksl * window / m_p of every particle, before the
  // window's forces are sent. Explicit coupling: throws UserError beyond the
  // stability limit; returns a warning (once per run) the first time the
  // accuracy limit is passed; "" otherwise.
  std::string check(const ParticleSet& particles, const std::vector<double>& ksl, std::uint64_t sync_point,
                    double time);

  double largest_ratio() const { return largest_; }
  // The largest ratio of the run, for the run's summary.
  void add_to(protocol::EndReport& report) const;

 private:
  Context context_;
  double largest_ = 0;
  bool warned_ = false;
  std::string warning_;  // the accuracy warning, kept for the summary
};

}  // namespace pfc::fluid
