#include "pfc/rigidbody/body_simulation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "pfc/core/assert.hpp"

namespace pfc::rigidbody {

namespace {
// Contact steps start when a wall is within this many times the distance the
// body can travel in one of the case's steps.
constexpr double kReachMargin = 2;
// Lubrication is explicit: its rate c/m times the step stays below this.
constexpr double kLubricationStep = 0.2;
}  // namespace

BodySimulation::BodySimulation(const BodyConfig& config)
    : config_(config),
      integrator_(config.mass, config.constraint),
      shape_(config.contact_shape()),
      state_(config.initial_state()),
      q0_(state_.q) {
  if (!config.walls.empty()) contacts_.emplace(config.walls, *config.contact, shape_, config.mass.mass);
  const WrenchFunction f = [this](const RigidState& s, double t, double h) { return wrench(s, t, h); };
  integrator_.restart(state_, t_, f);
}

Wrench BodySimulation::wrench(const RigidState& s, double /*t*/, double h) {
  Wrench w;
  w.force = config_.mass.mass * config_.gravity + fluid_.force + dem_.force;
  w.torque = fluid_.torque + dem_.torque;
  if (contacts_) {
    w += contacts_->wrench(s, h, config_.mass.principal_inertia.minCoeff());
    if (config_.lubrication.enabled())
      for (const auto& wall : contacts_->walls()) {
        const double gap = proximity(shape_, s, wall).gap;
        w.force += config_.lubrication.force(shape_.radius, gap, s.v.dot(wall.normal), wall.normal);
      }
  }
  return w;
}

void BodySimulation::step(double h) {
  const WrenchFunction f = [this](const RigidState& s, double t, double dt) { return wrench(s, t, dt); };
  const double before = contacts_ ? contacts_->report().nearest_gap : 0;  // < 0: in contact
  // The wall's wrench at the step's start: velocity Verlet kicks with both
  // ends of the step, so the reported impulse is the trapezoid of the two.
  const Wrench wall_before = contacts_ ? contacts_->report().wall : Wrench{};
  const Constraint& constraint = config_.constraint;
  if (constraint.type == ConstraintType::prescribed) {
    state_ = constraint.prescribed_state(t_ + h, q0_);
    wrench(state_, t_ + h, h);  // the contact and its report, for output
  } else if (constraint.held(t_)) {
    // Held: the pose stays; a step that crosses the release moves for the
    // part after it, from rest, with the forces of then.
    const double held = std::min(h, constraint.release_time - t_);
    wrench(state_, t_ + held, held);  // the contact and its report, for output
    if (held < h) {
      integrator_.restart(state_, t_ + held, f);
      integrator_.step(state_, t_ + held, h - held, f);
    }
  } else {
    integrator_.step(state_, t_, h, f);
  }
  t_ += h;
  if (!contacts_) return;
  const ContactReport& r = contacts_->report();
  wall_impulse_.force += 0.5 * h * (wall_before.force + r.wall.force);
  wall_impulse_.torque += 0.5 * h * (wall_before.torque + r.wall.torque);
  overlap_max_ = std::max(overlap_max_, r.overlap);
  // Time in contact: the step's share where the gap is negative, the gap
  // taken linear over the step.
  const double after = r.nearest_gap;
  if (before < 0 && after < 0)
    contact_time_ += h;
  else if (before < 0 || after < 0)
    contact_time_ += h * -std::min(before, after) / std::abs(after - before);
}

void BodySimulation::advance(double length, int steps, const Wrench& fluid, const Wrench& dem) {
  begin_window();
  advance_part(length, steps, fluid, dem);
}

void BodySimulation::begin_window() {
  wall_impulse_ = Wrench{};
  dem_impulse_ = Wrench{};
  interval_ = 0;
  overlap_max_ = 0;
  contact_time_ = 0;
}

Wrench BodySimulation::fluid_holding_the_body() const {
  Wrench w;
  w.force = -config_.mass.mass * config_.gravity;
  return w;
}

void BodySimulation::advance_part(double length, int steps, const Wrench& fluid, const Wrench& dem) {
  PFC_ASSERT(steps > 0 && length > 0, "advance_part({}, {})", length, steps);
  fluid_ = fluid;
  dem_ = dem;
  interval_ += length;
  dem_impulse_.force += length * dem.force;
  dem_impulse_.torque += length * dem.torque;
  const WrenchFunction f = [this](const RigidState& s, double t, double h) { return wrench(s, t, h); };
  integrator_.restart(state_, t_, f);  // the received forces changed
  const double h = length / steps;
  const double end = t_ + length;
  for (int k = 0; k < steps; ++k) {
    int sub = 1;
    if (contacts_) {
      // Within reach of a wall: steps of the contact's time scale (and of the
      // lubrication's rate); far from every wall: the case's step.
      double approach = 0;
      const WallProximity near = contacts_->nearest(state_, &approach);
      const double bound =
          shape_.kind == ContactShape::Kind::sphere ? shape_.radius : std::hypot(shape_.radius, 0.5 * shape_.length);
      const double accel = integrator_.last_wrench().force.norm() / config_.mass.mass;
      const double reach = (state_.v.norm() + state_.w.norm() * bound) * h + 0.5 * accel * h * h;
      const double lubricated = config_.lubrication.enabled() ? config_.lubrication.below_gap : 0.0;
      if (near.gap < kReachMargin * reach + lubricated) {
        double dt = contacts_->contact_step(state_, approach + accel * h);
        const double c = config_.lubrication.coefficient(shape_.radius, std::max(near.gap - reach, 0.0));
        if (c > 0) dt = std::min(dt, kLubricationStep * config_.mass.mass / c);
        sub = static_cast<int>(std::min(std::ceil(h / dt), 1e8));
      }
    }
    const double t_step_end = k + 1 == steps ? end : t_ + h;
    const double dt = (t_step_end - t_) / sub;
    for (int s = 0; s < sub; ++s) step(s + 1 == sub ? t_step_end - t_ : dt);
    contact_steps_ += static_cast<std::uint64_t>(sub > 1 ? sub : 0);
  }
  t_ = end;
}

RigidState BodySimulation::shape_state() const {
  RigidState s = state_;
  s.q = (state_.q * config_.mass.to_principal.conjugate()).normalized();
  return s;
}

TrajectoryRow BodySimulation::row() const {
  TrajectoryRow r;
  const RigidState s = shape_state();
  r.t = t_;
  r.x = s.x;
  r.q = s.q;
  r.v = s.v;
  r.w = s.w;
  r.fluid = fluid_;
  if (interval_ > 0) {
    r.dem.force = dem_impulse_.force / interval_;
    r.dem.torque = dem_impulse_.torque / interval_;
    r.wall.force = wall_impulse_.force / interval_;
    r.wall.torque = wall_impulse_.torque / interval_;
  }
  r.gap = contacts_ ? contacts_->nearest(state_).gap : std::numeric_limits<double>::quiet_NaN();
  r.overlap_max = overlap_max_;
  r.contact_time = contact_time_;
  return r;
}

std::string BodySimulation::hold_note() const {
  const double release = config_.constraint.release_time;
  return release > 0 ? fmt::format("; held at rest until t = {:g} s (constraint.release_time)", release) : "";
}

Vector3d BodySimulation::fluid_acceleration(const Wrench& fluid) const {
  // A held body does not move: nothing the fluid does to it can grow.
  if (config_.constraint.held(t_)) return Vector3d::Zero();
  const Matrix3d p = config_.constraint.translation_projector();
  return p * (fluid.force / config_.mass.mass + config_.gravity);
}

}  // namespace pfc::rigidbody
