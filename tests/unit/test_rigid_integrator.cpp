// The rigid-body integrator (rigidbody_service/include/pfc/rigidbody/rigid_integrator.hpp):
// second order (error ratio ~4 when the step halves, against a reference
// computed with a 64 times shorter step), unit quaternions, and for a free
// asymmetric body spinning near its intermediate axis (Dzhanibekov's flips)
// kinetic energy and world angular momentum kept over many flips.
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/rigidbody/rigid_integrator.hpp"

namespace {

using namespace pfc::rigidbody;

MassProperties asymmetric_body() {
  MassProperties m;
  m.mass = 2.0;
  m.volume = 1e-3;
  m.principal_inertia = Vector3d(1.0, 2.0, 3.0);
  return m;
}

// A heavy top on a spring: the centre of mass is pulled to the origin
// (F = -k x - c v), gravity acts at a point 0.3 m along the body's x axis
// (torque r x m g), and the spin is damped by -c_w w. With c = c_w = 0 the
// force depends on the position and orientation only.
WrenchFunction top(double damping) {
  return [damping](const RigidState& s, double, double) {
    Wrench w;
    w.force = -50.0 * s.x - damping * s.v;
    const Vector3d arm = s.q * Vector3d(0.3, 0, 0);
    w.torque = arm.cross(Vector3d(0, 0, -2.0 * 9.81)) - damping * s.w;
    return w;
  };
}

RigidState start() {
  RigidState s;
  s.x = Vector3d(0.1, -0.05, 0.02);
  s.q = Quaterniond(Eigen::AngleAxisd(0.4, Vector3d(1, 2, 3).normalized()));
  s.v = Vector3d(0.0, 0.3, -0.1);
  s.w = Vector3d(1.5, -0.7, 2.0);
  return s;
}

RigidState run(const WrenchFunction& f, double end, int steps, const Constraint& c = {}) {
  RigidIntegrator integrator(asymmetric_body(), c);
  RigidState s = start();
  c.project_velocities(s);
  integrator.restart(s, 0, f);
  const double h = end / steps;
  for (int k = 0; k < steps; ++k) integrator.step(s, k * h, h, f);
  return s;
}

double distance(const RigidState& a, const RigidState& b) {
  const double angle = a.q.angularDistance(b.q);
  return (a.x - b.x).norm() + angle + 0.1 * ((a.v - b.v).norm() + (a.w - b.w).norm());
}

void expect_second_order(const WrenchFunction& f, const char* what) {
  const double end = 1.0;
  const RigidState reference = run(f, end, 64 * 400);
  double previous = 0;
  for (int steps : {50, 100, 200, 400}) {
    const double error = distance(run(f, end, steps), reference);
    if (previous > 0) {
      const double ratio = previous / error;
      std::printf("%s: %d steps, error %.3e, ratio %.3f\n", what, steps, error, ratio);
      EXPECT_NEAR(ratio, 4.0, 0.4) << what << " at " << steps << " steps";
    }
    previous = error;
  }
}

TEST(RigidIntegrator, IsSecondOrderForPositionDependentForces) { expect_second_order(top(0), "conservative"); }

TEST(RigidIntegrator, IsSecondOrderWithVelocityDependentForces) { expect_second_order(top(0.8), "damped"); }

TEST(RigidIntegrator, KeepsTheQuaternionUnit) {
  const RigidState s = run(top(0), 10.0, 1000);
  EXPECT_NEAR(s.q.norm(), 1.0, 1e-14);
}

// Dzhanibekov: spin about the intermediate axis (I2) with a small
// perturbation; the body flips every ~29 s. Torque free: the kinetic energy
// and the world angular momentum are invariants.
TEST(RigidIntegrator, KeepsEnergyAndAngularMomentumOfAFreeBodyOverManyFlips) {
  const MassProperties m = asymmetric_body();
  RigidIntegrator integrator(m, Constraint{});
  const WrenchFunction none = [](const RigidState&, double, double) { return Wrench{}; };
  RigidState s;
  s.w = Vector3d(1e-3, 1.0, 1e-3);
  integrator.restart(s, 0, none);
  auto energy = [&](const RigidState& st) {
    const Vector3d pi = integrator.body_momentum(st.q, st.w);
    return 0.5 * pi.cwiseQuotient(m.principal_inertia).dot(pi);
  };
  auto momentum = [&](const RigidState& st) { return st.q * integrator.body_momentum(st.q, st.w); };
  const double e0 = energy(s);
  const Vector3d l0 = momentum(s);
  const double h = 0.01;
  int flips = 0;
  double last_sign = 1, worst_energy = 0, worst_momentum = 0;
  for (int k = 0; k < 60000; ++k) {  // 600 s
    integrator.step(s, k * h, h, none);
    const double w2 = (s.q.conjugate() * s.w).y();  // spin about the intermediate axis, body frame
    if (w2 * last_sign < -0.5) {
      ++flips;
      last_sign = -last_sign;
    }
    worst_energy = std::max(worst_energy, std::abs(energy(s) / e0 - 1));
    worst_momentum = std::max(worst_momentum, (momentum(s) - l0).norm() / l0.norm());
  }
  std::printf(
      "Dzhanibekov: %d flips in 600 s, step 0.01 s: largest relative energy error %.3e, "
      "angular momentum error %.3e\n",
      flips, worst_energy, worst_momentum);
  EXPECT_GE(flips, 15);
  EXPECT_LT(worst_energy, 1e-4);
  EXPECT_LT(worst_momentum, 1e-9);  // round-off over 60000 steps
}

TEST(RigidIntegrator, PlanarMotionStaysInItsPlaneAndTurnsAboutItsNormal) {
  Constraint c;
  c.type = ConstraintType::planar;
  c.normal = Vector3d(0, 1, 0);
  const RigidState s0 = start();
  const RigidState s = run(top(0.1), 2.0, 2000, c);
  EXPECT_NEAR(s.x.y(), s0.x.y(), 1e-14);
  EXPECT_NEAR(s.v.y(), 0, 1e-14);
  EXPECT_NEAR(s.w.x(), 0, 1e-14);
  EXPECT_NEAR(s.w.z(), 0, 1e-14);
  // The rotation since the start is about y only.
  const Eigen::AngleAxisd turn(s.q * s0.q.conjugate());
  EXPECT_GT(std::abs(turn.angle()), 0.1);
  EXPECT_NEAR(std::abs(turn.axis().y()), 1.0, 1e-9);
  EXPECT_NEAR(s.q.norm(), 1.0, 1e-14);
}

TEST(RigidIntegrator, LineAndFixedBodiesMoveOnlyAsAllowed) {
  Constraint line;
  line.type = ConstraintType::line;
  line.direction = Vector3d(0, 0, 1);
  const RigidState s0 = start();
  const RigidState s = run(top(0), 1.0, 1000, line);
  EXPECT_DOUBLE_EQ(s.x.x(), s0.x.x());
  EXPECT_DOUBLE_EQ(s.x.y(), s0.x.y());
  EXPECT_GT(std::abs(s.x.z() - s0.x.z()), 1e-3);
  EXPECT_EQ(s.w.norm(), 0.0);
  EXPECT_TRUE(s.q.isApprox(s0.q, 1e-15));
  // Along z the spring alone acts: x(t) = x0 cos(omega t) + v0/omega sin(omega t).
  const double omega = std::sqrt(50.0 / 2.0);
  EXPECT_NEAR(s.x.z(), s0.x.z() * std::cos(omega) + s0.v.z() / omega * std::sin(omega), 1e-5);

  Constraint fixed;
  fixed.type = ConstraintType::fixed;
  const RigidState f = run(top(0), 1.0, 100, fixed);
  EXPECT_EQ(f.x, s0.x);
  EXPECT_TRUE(f.q.isApprox(s0.q, 1e-15));
  EXPECT_EQ(f.v.norm() + f.w.norm(), 0.0);
}

}  // namespace
