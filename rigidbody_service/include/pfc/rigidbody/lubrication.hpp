#pragma once
// The normal lubrication force between the body and a plane wall for gaps the
// resolved fluid no longer follows: sphere-plane, leading order in h/R
// (Brenner 1961, Cox 1974), minus its value at the gap where it takes over,
//   F = -6 pi mu R^2 v_n (1/h - 1/h_0) n   for h < h_0 = below_gap,
// with h no smaller than min_gap (the force stays finite in contact). v_n is
// the velocity along the wall normal n: the force opposes approach and
// separation alike. It is zero at h_0, so it starts where the fluid's own
// resolved squeeze flow stops.
#include "pfc/rigidbody/rigid_state.hpp"
#include "pfc/rigidbody/wall_contact.hpp"

namespace pfc::rigidbody {

struct Lubrication {
  double viscosity = 0;  // dynamic [Pa s]
  double below_gap = 0;  // h_0 [m]
  double min_gap = 0;    // [m]

  bool enabled() const { return viscosity > 0; }
  // The force for gap `gap` and wall normal velocity v_n = v . n.
  Vector3d force(double radius, double gap, double normal_velocity, const Vector3d& normal) const;
  // The damping coefficient at `gap` [N s/m] (for the step it needs).
  double coefficient(double radius, double gap) const;
};

}  // namespace pfc::rigidbody
