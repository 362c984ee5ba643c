#pragma once
// A received body_traction or contact_forces array (protocols/fields.md:
// Fx Fy Fz Tx Ty Tz, the torque about the body's centre of mass) as a force
// and torque, checked before it reaches the body.
#include <cstdint>

#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

// Throws pfc::UserError naming the field, the column and the sync point the
// array was computed in when it does not hold 6 values or one is not finite
// (the producer diverged: the run stops before a NaN reaches the body).
Wrench wrench_from_field(const double* data, std::uint64_t count, const char* field, std::uint64_t sync_point);

}  // namespace pfc::rigidbody
