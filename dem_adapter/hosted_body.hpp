#pragma once
// The body integrated by pfc-liggghts itself (--body-dynamics FILE, the body's
// input file of pfc-rigidbody, docs/rigidbody-service.md), sub-cycled with the
// DEM. With pfc-rigidbody as a separate participant, the body moves a whole
// window with the contact force of the window before: where particles cannot
// give way (jammed between the body and a wall) the mesh is driven into them
// for a window and their force comes back a window late, many times the body's
// weight. Here the window runs in chunks of DEM steps (--body-chunk-steps):
// before each chunk the body advances over it with the particles' mean force
// of the chunk before and the fluid's traction of the window before (held for
// the window), and the wall mesh is moved to its pose at the chunk's end; the
// lag of the contact force is one chunk instead of one window.
// The same rigidbody library as pfc-rigidbody does the motion (constraints,
// wall contacts, lubrication, the instability guard, the trajectory file);
// the participant offers body_kinematics at the window's end and needs
// body_traction, as pfc-rigidbody does.
#include <array>
#include <cstdint>
#include <string>

#include "body_coupling.hpp"
#include "pfc/client/participant.hpp"
#include "pfc/rigidbody/body_config.hpp"
#include "pfc/rigidbody/body_simulation.hpp"
#include "pfc/rigidbody/instability_guard.hpp"
#include "pfc/rigidbody/trajectory_writer.hpp"

namespace pfc::dem {

class HostedBody {
 public:
  // `config` must outlive this object. `fluid_coupled`: the participant needs
  // body_traction.
  HostedBody(const rigidbody::BodyConfig& config, BodyCoupling& mesh, bool fluid_coupled, int chunk_steps,
             double dem_dt);

  int chunk_steps() const { return chunk_steps_; }
  // Before the window's chunks: the fluid's traction of the window before (or
  // the fluid holding the body before its first), checked by the guard.
  void start_window(const pfc::client::Participant& p, const pfc::client::Window& w);
  // Before a chunk of `steps` DEM steps: the body advances over it, the mesh
  // gets the rates to its new pose.
  void before_chunk(int steps);
  // After the chunk: its mean contact force and torque (about the centre of mass).
  void after_chunk(const std::array<double, 6>& contact);
  // After the window's chunks: body_kinematics at its end, the trajectory row.
  void finish_window(pfc::client::Participant& p);

  std::uint64_t contact_steps() const { return body_.contact_steps(); }
  std::uint64_t chunks() const { return chunks_; }
  std::string hold_note() const { return body_.hold_note(); }

 private:
  BodyCoupling& mesh_;
  rigidbody::BodySimulation body_;
  rigidbody::TrajectoryWriter trajectory_;
  rigidbody::InstabilityGuard guard_;
  bool fluid_coupled_ = false;
  int chunk_steps_ = 1;
  double dem_dt_ = 0;
  rigidbody::Wrench fluid_, contact_;  // contact_: the last chunk's
  std::uint64_t chunks_ = 0;
};

}  // namespace pfc::dem
