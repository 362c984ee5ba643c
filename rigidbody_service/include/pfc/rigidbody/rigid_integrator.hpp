#pragma once
// Newton-Euler time stepping, second order, with the orientation a unit
// quaternion by construction:
//   translation  velocity Verlet (kick v by h/2, drift x by h, kick by h/2)
//   rotation     the same kick-drift-kick on the body-frame angular momentum
//                pi = I w_body; the torque-free drift is the symmetric
//                splitting of the free rigid body into exact rotations about
//                the principal axes 1(h/2) 2(h/2) 3(h) 2(h/2) 1(h/2)
//                (Dullweber, Leimkuhler and McLachlan 1997): each is a
//                rotation, so |q| = 1 and |L| are kept exactly, and the
//                energy error stays bounded.
// Forces may depend on velocity (contact damping, lubrication): they are
// evaluated at the end of the drift with velocities predicted from the
// half-step ones and the previous acceleration, which keeps second order.
// A constraint removes forbidden components of force and torque; rotation
// about one axis (planar) integrates the one angular velocity exactly.
#include <functional>

#include "pfc/rigidbody/constraint.hpp"
#include "pfc/rigidbody/mass_properties.hpp"

namespace pfc::rigidbody {

// Force and torque on the body in state `s` at time `t`; `h` is the time since
// the previous evaluation of the step sequence (0 for a fresh start), for laws
// with history (the tangential contact spring).
using WrenchFunction = std::function<Wrench(const RigidState& s, double t, double h)>;

class RigidIntegrator {
 public:
  RigidIntegrator(const MassProperties& mass, const Constraint& constraint);

  // Evaluates the force at the current state (start of a run or after the
  // external force changed, e.g. a new traction at a window start).
  void restart(const RigidState& s, double t, const WrenchFunction& wrench);
  // One step from t to t + h. restart() must have been called once before.
  void step(RigidState& s, double t, double h, const WrenchFunction& wrench);

  // The last force and torque used (the one at the end of the last step) and
  // the acceleration of the centre of mass it gives.
  const Wrench& last_wrench() const { return wrench_; }
  Vector3d acceleration() const { return projector_ * wrench_.force / mass_.mass; }

  // Angular velocity (world) from the body-frame angular momentum, and back.
  Vector3d angular_velocity(const Quaterniond& q, const Vector3d& pi_body) const;
  Vector3d body_momentum(const Quaterniond& q, const Vector3d& w_world) const;

 private:
  void kick(RigidState& s, double h) const;  // half of velocity Verlet's velocity update, with wrench_
  void drift(RigidState& s, double h);
  RigidState predicted(const RigidState& s, double h) const;  // velocities at the end of the step

  MassProperties mass_;
  Constraint constraint_;
  Matrix3d projector_;
  RotationFreedom rotation_;
  Vector3d axis_;
  double axis_inertia_ = 0;  // about axis_ (constant under rotation about it)
  Wrench wrench_;
  bool started_ = false;
};

}  // namespace pfc::rigidbody
