#pragma once
// The body's trajectory as CSV, one row per window (or per output step of a
// standalone run). Columns (docs/rigidbody-service.md, "Output"):
//   t x y z q0 q1 q2 q3 vx vy vz wx wy wz
//   fluid_fx fluid_fy fluid_fz fluid_tx fluid_ty fluid_tz   received body_traction
//   dem_fx dem_fy dem_fz dem_tx dem_ty dem_tz               received contact_forces
//   wall_fx wall_fy wall_fz wall_tx wall_ty wall_tz         body-wall contact, mean over the row's interval
//   gap overlap_max contact_time                            nearest wall gap at t; largest overlap and
//                                                           time in wall contact within the interval
// The orientation is that of the shape's own frame (as given in the input).
#include <fstream>
#include <string>

#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

struct TrajectoryRow {
  double t = 0;
  Vector3d x, v, w;
  Quaterniond q;
  Wrench fluid, dem, wall;
  double gap = 0, overlap_max = 0, contact_time = 0;
};

class TrajectoryWriter {
 public:
  // Throws pfc::UserError naming the file when it cannot be written.
  explicit TrajectoryWriter(const std::string& path);
  void write(const TrajectoryRow& row);

 private:
  std::string path_;
  std::ofstream out_;
};

}  // namespace pfc::rigidbody
