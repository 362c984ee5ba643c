#pragma once
// Soft-sphere contact between the body and plane walls, with the laws of the
// design paper's Table 1 (docs/rigidbody-service.md, "Contact"):
//   normal      Hertz F = 4/3 E* sqrt(R*) d^1.5 plus the damping
//               -2 sqrt(5/6) c_n sqrt(m* S_n) v_n, S_n = 2 E* sqrt(R* d),
//               c_n = -ln e / sqrt(pi^2 + ln^2 e); the total may become
//               tensile at the end of a contact (then the restitution equals e)
//   tangential  Mindlin's no-slip stiffness k_t = 8 G* sqrt(R* d) on an
//               incremental spring (the force is kept and rotated with the
//               tangent plane), capped at mu F_n (Coulomb)
//   rolling     a torque mu_r R F_n opposing the rolling angular velocity
// A wall is rigid and of infinite mass: m* = m, R* = R (the body's radius).
// Shapes: sphere and cylinder; a cylinder touches a plane at its point
// farthest along -normal: a rim point; the face's centre when the axis is
// along the normal; the middle of the lowest side line when the axis is
// parallel to the wall.
#include <string>
#include <vector>

#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

struct Wall {
  std::string name;
  Vector3d point = Vector3d::Zero();
  Vector3d normal = Vector3d::UnitZ();  // unit, pointing to the side the body is on
};

struct ContactLaw {
  double youngs_modulus = 0;  // body [Pa]
  double poisson_ratio = 0;
  double wall_youngs_modulus = 0;  // 0: rigid wall
  double wall_poisson_ratio = 0;
  double restitution = 1;       // (0, 1]
  double friction = 0;          // Coulomb coefficient
  double rolling_friction = 0;  // mu_r (dimensionless)

  double effective_modulus() const;        // E* [Pa]
  double effective_shear_modulus() const;  // G* [Pa]
  double damping_ratio() const;            // c_n of Table 1
};

// The body's shape as contact sees it (in the principal = shape frame for
// the sphere and cylinder, whose inertia is diagonal there).
struct ContactShape {
  enum class Kind { sphere, cylinder } kind = Kind::sphere;
  double radius = 0;
  double length = 0;  // cylinder, along the body z axis
};

// The body point farthest along -normal and its gap to the wall [m]
// (negative: overlap).
struct WallProximity {
  Vector3d point = Vector3d::Zero();
  double gap = 0;
};
WallProximity proximity(const ContactShape& shape, const RigidState& s, const Wall& wall);

// What the contacts did over the last evaluation, for output.
struct ContactReport {
  Wrench wall;             // sum over walls
  double overlap = 0;      // largest overlap over walls [m] (0 when none)
  double nearest_gap = 0;  // smallest gap over walls [m] (negative in contact)
  std::string nearest_wall;
};

class WallContacts {
 public:
  WallContacts(std::vector<Wall> walls, ContactLaw law, ContactShape shape, double mass);

  // The contact force and torque in state `s`; advances the tangential springs
  // by `h` (0: only evaluates).
  Wrench wrench(const RigidState& s, double h, double rolling_inertia);
  const ContactReport& report() const { return report_; }
  bool empty() const { return walls_.empty(); }
  const std::vector<Wall>& walls() const { return walls_; }

  // The step the contact needs: t_c / 100 of Hertz at the approach speed
  // `speed` (or of the current stiffness when in contact, when shorter).
  double contact_step(const RigidState& s, double speed) const;
  // The smallest gap over walls [m] and the speed of approach to that wall [m/s].
  WallProximity nearest(const RigidState& s, double* approach_speed = nullptr) const;
  // Hertz's contact duration for an impact at `speed` [s].
  double hertz_contact_time(double speed) const;

 private:
  std::vector<Wall> walls_;
  ContactLaw law_;
  ContactShape shape_;
  double mass_ = 0;
  double e_star_ = 0, g_star_ = 0, damping_ = 0;
  std::vector<Vector3d> tangential_;  // the spring force per wall [N], in its tangent plane
  ContactReport report_;
};

}  // namespace pfc::rigidbody
