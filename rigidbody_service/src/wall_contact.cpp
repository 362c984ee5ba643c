#include "pfc/rigidbody/wall_contact.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "pfc/core/assert.hpp"

namespace pfc::rigidbody {

namespace {
constexpr double kPi = 3.14159265358979323846;
// Steps per Hertz contact duration. The force's sqrt(overlap) dependence
// makes the error fall slowly with the step near the contact's start and end;
// cases/body_wall_impact/README.md has the errors at this resolution.
constexpr double kStepsPerContact = 100;
// The speed below which an approach counts as this slow (keeps t_c finite).
constexpr double kSlowestApproach = 1e-6;
}  // namespace

double ContactLaw::effective_modulus() const {
  double inv = (1 - poisson_ratio * poisson_ratio) / youngs_modulus;
  if (wall_youngs_modulus > 0) inv += (1 - wall_poisson_ratio * wall_poisson_ratio) / wall_youngs_modulus;
  return 1 / inv;
}

double ContactLaw::effective_shear_modulus() const {
  // 1/G* = (2 - nu1)/G1 + (2 - nu2)/G2 with G = E / (2 (1 + nu)).
  double inv = 2 * (2 - poisson_ratio) * (1 + poisson_ratio) / youngs_modulus;
  if (wall_youngs_modulus > 0) inv += 2 * (2 - wall_poisson_ratio) * (1 + wall_poisson_ratio) / wall_youngs_modulus;
  return 1 / inv;
}

double ContactLaw::damping_ratio() const {
  const double l = std::log(restitution);
  return -l / std::sqrt(kPi * kPi + l * l);
}

WallProximity proximity(const ContactShape& shape, const RigidState& s, const Wall& wall) {
  WallProximity p;
  const Vector3d& n = wall.normal;
  if (shape.kind == ContactShape::Kind::sphere) {
    p.point = s.x - shape.radius * n;
  } else {
    const Vector3d axis = s.q * Vector3d::UnitZ();
    const double along = -n.dot(axis);
    // The end face that lies toward the wall, then the rim point farthest
    // along -n; an axis parallel to the wall touches along a whole side line:
    // its middle, below the centre.
    const double tilt = std::abs(along) < 1e-9 ? 0.0 : (along > 0 ? 0.5 : -0.5);
    const Vector3d end = s.x + tilt * shape.length * axis;
    const Vector3d side = -n - along * axis;
    const double side_norm = side.norm();
    p.point = side_norm > 1e-12 ? Vector3d(end + shape.radius * side / side_norm) : end;
  }
  p.gap = n.dot(p.point - wall.point);
  return p;
}

WallContacts::WallContacts(std::vector<Wall> walls, ContactLaw law, ContactShape shape, double mass)
    : walls_(std::move(walls)),
      law_(law),
      shape_(shape),
      mass_(mass),
      e_star_(law.effective_modulus()),
      g_star_(law.effective_shear_modulus()),
      damping_(law.damping_ratio()),
      tangential_(walls_.size(), Vector3d::Zero()) {}

Wrench WallContacts::wrench(const RigidState& s, double h, double rolling_inertia) {
  Wrench total;
  report_ = ContactReport{};
  report_.nearest_gap = std::numeric_limits<double>::infinity();
  const double r = shape_.radius;
  for (std::size_t i = 0; i < walls_.size(); ++i) {
    const Vector3d& n = walls_[i].normal;
    const WallProximity p = proximity(shape_, s, walls_[i]);
    if (p.gap < report_.nearest_gap) {
      report_.nearest_gap = p.gap;
      report_.nearest_wall = walls_[i].name;
    }
    const double overlap = -p.gap;
    if (overlap <= 0) {
      tangential_[i].setZero();  // the contact ended: the spring forgets
      continue;
    }
    report_.overlap = std::max(report_.overlap, overlap);
    const Vector3d arm = p.point - s.x;
    const Vector3d v_contact = s.v + s.w.cross(arm);
    const double v_n = v_contact.dot(n);  // < 0 approaching
    const double root = std::sqrt(r * overlap);
    const double stiffness = 2 * e_star_ * root;  // S_n = dF/d overlap
    // Hertz plus Tsuji-type damping; the sum may be tensile (see the header).
    const double f_n =
        4.0 / 3.0 * e_star_ * root * overlap - 2 * std::sqrt(5.0 / 6.0) * damping_ * std::sqrt(mass_ * stiffness) * v_n;
    const double f_press = std::max(f_n, 0.0);

    // Mindlin's no-slip stiffness on an incremental spring, kept in the tangent plane.
    Vector3d& f_t = tangential_[i];
    const double kept = f_t.norm();
    f_t -= f_t.dot(n) * n;
    if (const double now = f_t.norm(); now > 0) f_t *= kept / now;
    const Vector3d v_t = v_contact - v_n * n;
    f_t -= 8 * g_star_ * root * h * v_t;
    const double cap = law_.friction * f_press;
    if (const double m = f_t.norm(); m > cap) f_t *= m > 0 ? cap / m : 0.0;

    Wrench w;
    w.force = f_n * n + f_t;
    w.torque = arm.cross(w.force);
    // Rolling resistance against the rolling part of the angular velocity,
    // no larger than what stops it within the step.
    const Vector3d roll = s.w - s.w.dot(n) * n;
    if (const double rate = roll.norm(); rate > 0 && law_.rolling_friction > 0) {
      double torque = law_.rolling_friction * r * f_press;
      if (h > 0) torque = std::min(torque, rolling_inertia * rate / h);
      w.torque -= torque * roll / rate;
    }
    total += w;
  }
  report_.wall = total;
  return total;
}

double WallContacts::hertz_contact_time(double speed) const {
  const double r = shape_.radius;
  return 2.868 * std::pow(mass_ * mass_ / (r * e_star_ * e_star_ * std::max(speed, kSlowestApproach)), 0.2);
}

double WallContacts::contact_step(const RigidState& s, double speed) const {
  double step = hertz_contact_time(speed) / kStepsPerContact;
  const WallProximity p = nearest(s);
  if (p.gap < 0) {
    const double stiffness = 2 * e_star_ * std::sqrt(shape_.radius * -p.gap);
    step = std::min(step, 2 * kPi * std::sqrt(mass_ / stiffness) / kStepsPerContact);
  }
  return step;
}

WallProximity WallContacts::nearest(const RigidState& s, double* approach_speed) const {
  WallProximity best;
  best.gap = std::numeric_limits<double>::infinity();
  for (const auto& wall : walls_) {
    const WallProximity p = proximity(shape_, s, wall);
    if (p.gap < best.gap) {
      best = p;
      if (approach_speed) *approach_speed = std::max(0.0, -(s.v + s.w.cross(p.point - s.x)).dot(wall.normal));
    }
  }
  return best;
}

}  // namespace pfc::rigidbody
