#pragma once
// The body over time: integrates its motion under gravity, the received
// forces (fluid traction, DEM contact forces) and its own wall contacts and
// lubrication, taking as many steps inside an interval as the contact needs.
#include <cstdint>
#include <string>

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
  // One call per coupling window: its row reports that interval.
  void advance(double length, int steps, const Wrench& fluid, const Wrench& dem);
  // A window advanced in parts (a host that sub-cycles the body with the DEM,
  // each part with the contact force of the part before): begin_window(), then
  // advance_part() for each part; row() reports the whole window, its DEM force
  // being the mean of the parts' (their impulse / the window).
  void begin_window();
  void advance_part(double length, int steps, const Wrench& fluid, const Wrench& dem);

  double time() const { return t_; }
  const RigidState& state() const { return state_; }  // principal frame
  // Position, shape-frame orientation and velocities, as sent to the fluid.
  RigidState shape_state() const;
  // The row for the window advance() (or the parts since begin_window()) just did.
  TrajectoryRow row() const;
  // The acceleration the fluid traction and gravity give, constraint applied:
  // the guard's quantity. DEM contact forces are left out: they are not part
  // of the added-mass instability, and the impacts of particles make them
  // change sign from window to window on their own.
  Vector3d fluid_acceleration(const Wrench& fluid) const;
  std::uint64_t contact_steps() const { return contact_steps_; }
  // For a program's end line: "; held at rest until t = ... s (...)" for a body
  // with a release time, empty for one free from the start.
  std::string hold_note() const;
  // The fluid's wrench for a window before the fluid's first traction arrives:
  // it holds the body (gravity balanced, no torque), as the fluid at rest does
  // at once; a window of free fall would be an impulsive start.
  Wrench fluid_holding_the_body() const;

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
  // Accumulated over the window: wall and DEM impulses, largest overlap, contact time.
  Wrench wall_impulse_, dem_impulse_;
  double interval_ = 0, overlap_max_ = 0, contact_time_ = 0;
  std::uint64_t contact_steps_ = 0;
};

}  // namespace pfc::rigidbody
