#pragma once
// Stops a coupled run before the staggered fluid-body coupling blows up. With
// a body light against the fluid, the fluid's added mass makes the explicit
// exchange of one window unstable: the acceleration the fluid gives the body
// flips sign from window to window with a growing amplitude. The guard looks
// at the acceleration the fluid traction and gravity give per window (DEM
// contact and wall contact are not part of it: particle impacts flip the sign
// of the contact force without any instability), and fails when
//   - it has flipped sign with a growing magnitude `oscillation_windows`
//     windows in a row (above a floor of 1e-3 of the largest allowed), or
//   - its magnitude exceeds `max_acceleration`.
#include <cstdint>
#include <optional>
#include <string>

#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

struct GuardSettings {
  double max_acceleration = 1000;  // [m/s2]
  int oscillation_windows = 6;
};

class InstabilityGuard {
 public:
  explicit InstabilityGuard(GuardSettings settings) : settings_(settings) {}
  // The acceleration of window `sync_point`. Throws pfc::UserError naming the
  // quantity, the sync point and the fixes when it grows unstably.
  void check(std::uint64_t sync_point, const Vector3d& acceleration);

 private:
  GuardSettings settings_;
  std::optional<Vector3d> previous_;
  int flips_ = 0;
};

}  // namespace pfc::rigidbody
