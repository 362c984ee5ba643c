#include "couplingMonitor.H"

#include <filesystem>

#include "pfc/core/user_error.hpp"

namespace pfc::fluid {
namespace {
double clock_seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
}  // namespace

CouplingMonitor::CouplingMonitor(const std::string& path) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  file_ = std::fopen(path.c_str(), "w");
  if (!file_) throw UserError("cannot write the monitor file " + path);
  std::fprintf(file_,
               "time,window,particles,outside,near_boundary,particle_volume,deposited_volume,moved_volume,"
               "max_solid_fraction,pressure_drop,drag_x,drag_y,drag_z,fluid_source_x,fluid_source_y,fluid_source_z,"
               "newton_relative_error,p_initial_residual,seconds_fluid,seconds_locate,seconds_forces,"
               "seconds_openfoam,seconds_coupling_models,seconds_client_wait,seconds_client_send,clock_window_start,"
               "clock_window_end,continuity_error,max_non_orthogonality,max_skewness,min_cell_volume,seconds_body,"
               "body_x,body_y,body_z,body_gap,body_frozen,body_Fx,body_Fy,body_Fz,body_Tx,body_Ty,body_Tz,max_courant,"
               "p_corrector_residual,p_correctors\n");
}

CouplingMonitor::~CouplingMonitor() {
  if (file_) std::fclose(file_);
}

void CouplingMonitor::write(double time, unsigned long window, const CouplingReport& r, double pressure_drop,
                            double pressure_residual, double seconds_fluid, const WindowTimings& t,
                            double continuity_error, const MeshQualityReport& q, const BodyReport& b,
                            const SolutionReport& solution) {
  std::fprintf(file_,
               "%.9g,%lu,%zu,%zu,%zu,%.9g,%.9g,%.9g,%.6g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.3e,%.3e,%.6g,%.6g,%.6g,"
               "%.6e,%.6e,%.6e,%.6e,%.9f,%.9f,%.3e,%.6g,%.6g,%.6g,%.6e,%.12g,%.12g,%.12g,%.9g,%d,%.9g,%.9g,%.9g,"
               "%.9g,%.9g,%.9g,%.6g,%.3e,%d\n",
               time, window, r.particles, r.outside, r.near_boundary, r.particle_volume, r.deposited_volume,
               r.moved_volume, r.max_solid_fraction, pressure_drop, r.drag_sum.x(), r.drag_sum.y(), r.drag_sum.z(),
               r.fluid_source_sum.x(), r.fluid_source_sum.y(), r.fluid_source_sum.z(), r.newton_relative_error,
               pressure_residual, seconds_fluid, r.seconds_locate, r.seconds_forces, t.seconds_openfoam,
               t.seconds_coupling_models, t.seconds_client_wait, t.seconds_client_send, clock_seconds(t.started),
               clock_seconds(t.finished), continuity_error, q.max_non_orthogonality, q.max_skewness, q.min_volume,
               t.seconds_body, b.centre.x(), b.centre.y(), b.centre.z(), b.gap, b.frozen ? 1 : 0, b.force.x(),
               b.force.y(), b.force.z(), b.torque.x(), b.torque.y(), b.torque.z(), solution.max_courant,
               solution.corrector_residual, solution.correctors);
  std::fflush(file_);
}

}  // namespace pfc::fluid
