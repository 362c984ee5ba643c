#pragma once
// What pfc-liggghts does with the body each window (--body-mesh NAME):
//  - moving (the participant needs body_kinematics): before the window's DEM
//    steps, the mesh's current pose is fitted to its nodes and the movers get
//    the rates that carry it from there to the body's pose at the window's end
//    (velocities = (target - current) / window: no drift). The mesh as the
//    script placed it is the body at t = 0; its orientation then is taken as
//    the first received orientation turned back by the received angular
//    velocity over the first window, its centre of mass (the reference point)
//    must be the first received position less velocity x window.
//  - contact forces (it offers contact_forces): the particles' force and torque
//    on the mesh (about its moving reference point, the body's centre of mass)
//    summed at every DEM step of the window and divided by the steps: the
//    window's impulse / window. When the first window starts at a multiple of
//    the DEM steps per window, LIGGGHTS' fix ave/time sums them; otherwise the
//    window runs one step per `run` and they are summed here.
//  - hosted (--body-dynamics: this program integrates the body, hosted_body.hpp):
//    the window runs in chunks of DEM steps; before each chunk the mesh gets the
//    rates to the body's pose at the chunk's end (move_to), after it the chunk's
//    mean force and torque are read (finish_chunk), by fix ave/time over the
//    chunk's steps or summed per step as above.
// Each window's pose goes to a CSV file (--body-pose-file).
#include <array>
#include <cstdint>
#include <cstdio>
#include <string>

#include "body_wall_mesh.hpp"
#include "pfc/client/participant.hpp"

namespace pfc::dem {

class BodyCoupling {
 public:
  struct Options {
    bool move = false;         // needs body_kinematics
    bool send_forces = false;  // offers contact_forces
    std::string pose_file;     // "" : none
    bool hosted = false;       // the body is integrated here (--body-dynamics)
    int substeps = 1;          // DEM steps per window
    int chunk_steps = 1;       // hosted: DEM steps per chunk (a divisor of substeps)
    double dem_dt = 0;         // [s]
  };
  BodyCoupling(BodyWallMesh& mesh, Options options);
  ~BodyCoupling();
  BodyCoupling(const BodyCoupling&) = delete;
  BodyCoupling& operator=(const BodyCoupling&) = delete;

  // Before the window's steps; reads body_kinematics from `p` when moving.
  void start_window(const pfc::client::Participant& p, const pfc::client::Window& w);
  // Hosted: the body's pose at t = 0 (the mesh as the script placed it must be
  // there), before the first window.
  void start_hosted(const Vector3d& x, const Quaterniond& q);
  // Hosted: the rates that take the mesh to the body's pose (x, q) in `steps` DEM steps.
  void move_to(const Vector3d& x, const Quaterniond& q, int steps);
  // Hosted: after a chunk's DEM steps, their mean force and torque.
  std::array<double, 6> finish_chunk(int steps);
  // After each DEM step (only while per_step()): adds that step's force and torque.
  void after_step();
  // After the window's steps: the window's mean force and torque (contact_forces),
  // and the pose row.
  std::array<double, 6> finish_window(const pfc::client::Window& w);
  bool per_step() const { return measures_forces() && !averaged_; }
  bool measures_forces() const { return options_.send_forces || options_.hosted; }
  bool sends_forces() const { return options_.send_forces; }

  // Largest distance of the mesh from the body's pose at a window's end so far
  // [m] (centre of mass, and the angle times the mesh size), for the log.
  double largest_offset() const { return largest_offset_; }

 private:
  RigidPose measured(double& residual) const;  // the mesh's pose from its nodes
  // A UserError when the reference point is away from the body's centre of
  // mass at the start, x0.
  void check_reference_point(const Vector3d& x0, const std::string& before, const std::string& after) const;
  void start(const pfc::client::Participant& p, const pfc::client::Window& w, const double* k);
  void write_row(long long window, double time, const RigidPose& pose, double residual,
                 const std::array<double, 6>& sent);

  BodyWallMesh& mesh_;
  Options options_;
  std::FILE* file_ = nullptr;
  bool started_ = false;
  Vector3d c0_;                                 // the reference point as the script placed it
  Matrix3d body_start_ = Matrix3d::Identity();  // the body's orientation at t = 0
  RigidPose target_;                            // the mesh's pose at the end of this window
  std::array<double, 6> sum_{};                 // the window's per-step (or chunk x steps) sum
  int summed_ = 0;                              // steps in sum_
  std::array<double, 6> chunk_sum_{};           // hosted, per step: the chunk's
  int chunk_summed_ = 0;
  bool averaged_ = false;  // LIGGGHTS' fix ave/time sums the steps (windows start at multiples of the steps)
  double largest_offset_ = 0;
};

}  // namespace pfc::dem
