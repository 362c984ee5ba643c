#pragma once
// What the body may do: which translations and rotations are free.
//   free        6 degrees of freedom
//   fixed       none: the body stays where it is
//   planar      translation in the plane normal to `normal`, rotation about
//               `normal` only (the pseudo-2D bed's tube)
//   line        translation along `direction` only, no rotation (a body on a
//               symmetry axis of a quarter domain)
//   prescribed  position and rotation angle about `axis` are functions of t;
//               velocities are their derivatives
// A free, planar or line body may be held at its initial pose, at rest, until
// `release_time`: the flow around it develops first (a tube released into a
// bed that is already bubbling), then it moves under its constraint.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pfc/rigidbody/motion_expression.hpp"
#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

enum class ConstraintType { free, fixed, planar, line, prescribed };

// How the integrator treats rotation under a constraint.
enum class RotationFreedom { none, about_axis, free };

struct PrescribedMotion {
  std::vector<MotionExpression> position;  // x y z [m]
  MotionExpression angle;                  // [rad] about `axis`, from the initial orientation
  Vector3d axis = Vector3d::UnitZ();       // unit, world frame
};

struct Constraint {
  ConstraintType type = ConstraintType::free;
  Vector3d normal = Vector3d::UnitZ();           // planar: unit
  Vector3d direction = Vector3d::UnitZ();        // line: unit
  std::shared_ptr<PrescribedMotion> prescribed;  // prescribed only
  double release_time = 0;                       // [s]; free, planar, line

  // Before release_time the body does not move, whatever the forces on it.
  bool held(double t) const { return t < release_time; }

  // The projector onto the allowed translations (identity for free, zero for
  // fixed and prescribed: the integrator does not move a prescribed body).
  Matrix3d translation_projector() const;
  RotationFreedom rotation() const;
  // The rotation axis (world) for RotationFreedom::about_axis.
  Vector3d rotation_axis() const { return normal; }
  // Removes the velocity components the constraint forbids.
  void project_velocities(RigidState& s) const;
  // Prescribed motion: the state at time t, with orientation `q0` at angle 0
  // (principal frame to world).
  RigidState prescribed_state(double t, const Quaterniond& q0) const;
};

const char* constraint_name(ConstraintType type);
std::optional<ConstraintType> constraint_from_name(const std::string& name);

}  // namespace pfc::rigidbody
