#pragma once
// The body_kinematics row of a state (protocols/fields.md): what pfc-rigidbody,
// or pfc-liggghts hosting the body, sends the fluid and the DEM.
#include <array>

#include "pfc/protocol/fields.hpp"
#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

std::array<double, protocol::fields::BodyKinematics::width> kinematics_row(const RigidState& shape_state);

}  // namespace pfc::rigidbody
