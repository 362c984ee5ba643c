#include "pfc/rigidbody/rigid_integrator.hpp"

#include "pfc/core/assert.hpp"

namespace pfc::rigidbody {

namespace {
// The exact flow of the free-rotor part pi_k^2 / (2 I_k) for time h: the body
// turns about its principal axis k by h pi_k / I_k; the body-frame momentum
// turns the other way.
void rotate_about_principal(int k, double h, const Vector3d& inertia, Quaterniond& q, Vector3d& pi) {
  const double angle = h * pi[k] / inertia[k];
  const Eigen::AngleAxisd turn(angle, Vector3d::Unit(k));
  q = q * Quaterniond(turn);
  pi = Eigen::AngleAxisd(-angle, Vector3d::Unit(k)) * pi;
}
}  // namespace

RigidIntegrator::RigidIntegrator(const MassProperties& mass, const Constraint& constraint)
    : mass_(mass),
      constraint_(constraint),
      projector_(constraint.translation_projector()),
      rotation_(constraint.rotation()),
      axis_(constraint.rotation_axis()) {
  PFC_ASSERT(mass.mass > 0 && mass.principal_inertia.minCoeff() > 0, "mass {} and inertia {} {} {} must be positive",
             mass.mass, mass.principal_inertia.x(), mass.principal_inertia.y(), mass.principal_inertia.z());
}

Vector3d RigidIntegrator::angular_velocity(const Quaterniond& q, const Vector3d& pi_body) const {
  return q * pi_body.cwiseQuotient(mass_.principal_inertia);
}

Vector3d RigidIntegrator::body_momentum(const Quaterniond& q, const Vector3d& w_world) const {
  return mass_.principal_inertia.cwiseProduct(q.conjugate() * w_world);
}

void RigidIntegrator::restart(const RigidState& s, double t, const WrenchFunction& wrench) {
  // Under rotation about a fixed axis n the moment n' R I R' n does not change.
  const Vector3d n_body = s.q.conjugate() * axis_;
  axis_inertia_ = n_body.dot(mass_.principal_inertia.cwiseProduct(n_body));
  wrench_ = wrench(s, t, 0);
  started_ = true;
}

void RigidIntegrator::kick(RigidState& s, double h) const {
  s.v += h * projector_ * wrench_.force / mass_.mass;
  switch (rotation_) {
    case RotationFreedom::free: {
      const Vector3d pi = body_momentum(s.q, s.w) + h * (s.q.conjugate() * wrench_.torque);
      s.w = angular_velocity(s.q, pi);
      break;
    }
    case RotationFreedom::about_axis:
      s.w = axis_ * (axis_.dot(s.w) + h * axis_.dot(wrench_.torque) / axis_inertia_);
      break;
    case RotationFreedom::none: s.w.setZero(); break;
  }
}

void RigidIntegrator::drift(RigidState& s, double h) {
  s.x += h * s.v;
  switch (rotation_) {
    case RotationFreedom::free: {
      Vector3d pi = body_momentum(s.q, s.w);
      const Vector3d& inertia = mass_.principal_inertia;
      rotate_about_principal(0, 0.5 * h, inertia, s.q, pi);
      rotate_about_principal(1, 0.5 * h, inertia, s.q, pi);
      rotate_about_principal(2, h, inertia, s.q, pi);
      rotate_about_principal(1, 0.5 * h, inertia, s.q, pi);
      rotate_about_principal(0, 0.5 * h, inertia, s.q, pi);
      s.q.normalize();  // against round-off only: each factor is a rotation
      s.w = angular_velocity(s.q, pi);
      break;
    }
    case RotationFreedom::about_axis:
      s.q = (Quaterniond(Eigen::AngleAxisd(h * axis_.dot(s.w), axis_)) * s.q).normalized();
      break;
    case RotationFreedom::none: break;
  }
}

RigidState RigidIntegrator::predicted(const RigidState& s, double h) const {
  // Velocities at the end of the step from the half-step ones and the last
  // acceleration: second-order accurate inputs for velocity-dependent forces.
  RigidState p = s;
  kick(p, 0.5 * h);
  return p;
}

void RigidIntegrator::step(RigidState& s, double t, double h, const WrenchFunction& wrench) {
  PFC_ASSERT(started_, "RigidIntegrator::step before restart()");
  kick(s, 0.5 * h);
  drift(s, h);
  wrench_ = wrench(predicted(s, h), t + h, h);
  kick(s, 0.5 * h);
}

}  // namespace pfc::rigidbody
