#include "pfc/rigidbody/trajectory_writer.hpp"

#include <fmt/format.h>

#include <filesystem>

#include "pfc/core/user_error.hpp"

namespace pfc::rigidbody {

namespace {
// The trajectory's folder (e.g. a case's run/), made when missing.
const std::string& with_folder(const std::string& path) {
  std::error_code ignored;  // a failure shows when the file is opened
  std::filesystem::create_directories(std::filesystem::path(path).parent_path(), ignored);
  return path;
}
}  // namespace

TrajectoryWriter::TrajectoryWriter(const std::string& path) : path_(path), out_(with_folder(path)) {
  if (!out_)
    throw UserError(
        fmt::format("{}: cannot write the trajectory (output.trajectory): check the path and its permissions", path));
  out_ << "t,x,y,z,q0,q1,q2,q3,vx,vy,vz,wx,wy,wz,"
          "fluid_fx,fluid_fy,fluid_fz,fluid_tx,fluid_ty,fluid_tz,"
          "dem_fx,dem_fy,dem_fz,dem_tx,dem_ty,dem_tz,"
          "wall_fx,wall_fy,wall_fz,wall_tx,wall_ty,wall_tz,"
          "gap,overlap_max,contact_time\n";
}

void TrajectoryWriter::write(const TrajectoryRow& r) {
  auto v3 = [](const Vector3d& v) { return fmt::format("{:.12g},{:.12g},{:.12g}", v.x(), v.y(), v.z()); };
  auto w6 = [&](const Wrench& w) { return v3(w.force) + "," + v3(w.torque); };
  out_ << fmt::format("{:.12g},{},{:.12g},{:.12g},{:.12g},{:.12g},{},{},{},{},{},{:.12g},{:.12g},{:.12g}\n", r.t,
                      v3(r.x), r.q.w(), r.q.x(), r.q.y(), r.q.z(), v3(r.v), v3(r.w), w6(r.fluid), w6(r.dem), w6(r.wall),
                      r.gap, r.overlap_max, r.contact_time);
  out_.flush();
  if (!out_) throw UserError(fmt::format("{}: writing the trajectory failed (disk full?)", path_));
}

}  // namespace pfc::rigidbody
