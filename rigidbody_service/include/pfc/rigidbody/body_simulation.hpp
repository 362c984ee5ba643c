#pragma once
// The body over time: integrates its motion under gravity, the received
// forces (fluid traction, DEM contact forces) and its own wall contacts and
// lubrication, taking as many steps inside an interval as the contact needs.
#include <cstdint>

#include "pfc/rigidbody/body_config.hpp"
#include "pfc/rigidbody/rigid_integrator.hpp"
#include "pfc/rigidbody/trajectory_writer.hpp"

namespace pfc::rigidbody {

class BodySimulation {
 public:
  explicit BodySimulation(const BodyConfig& config);

  // Advances from time() by `length` in `steps` equal steps (the case's dt),
  // each split further into contact steps while a wall is within reach, under
  // the constant received forces `fluid` and `dem` (force, torque about the
  // centre of mass).
  void advance(double length, int steps, const Wrench& fluid, const Wrench& dem);

  double time() const { return t_; }
  const RigidState& state() const { return state_; }  // principal frame
  // Position, shape-frame orientation and velocities, as sent to the fluid.
  RigidState shape_state() const;
  // The row for the interval advance() just did.
  TrajectoryRow row() const;
  // The acceleration the fluid traction and gravity give, constraint applied:
  // the guard's quantity. DEM contact forces are left out: they are not part
  // of the added-mass instability, and the impacts of particles make them
  // change sign from window to window on their own.
  Vector3d fluid_acceleration(const Wrench& fluid) const;
  std::uint64_t contact_steps() const { return contact_steps_; }

 private:
  Wrench wrench(const RigidState& s, double t, double h);
  void step(double h);

  const BodyConfig& config_;
  RigidIntegrator integrator_;
  std::optional<WallContacts> contacts_;
  ContactShape shape_;
  RigidState state_;
  Quaterniond q0_;  // principal orientation at t = 0 (prescribed rotation starts from it)
  double t_ = 0;
  Wrench fluid_, dem_;
  // Accumulated over the last advance(): mean wall force, largest overlap, contact time.
  Wrench wall_impulse_;
  double interval_ = 0, overlap_max_ = 0, contact_time_ = 0;
  std::uint64_t contact_steps_ = 0;
};

}  // namespace pfc::rigidbody
