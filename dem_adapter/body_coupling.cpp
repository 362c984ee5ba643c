#include "body_coupling.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cmath>
#include <cstring>

#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::dem {
namespace {
using pfc::protocol::fields::BodyKinematics;

// The reference point may be off the received centre of mass by this share of
// the mesh's size at the start (the estimate x1 - v1 window is exact for a
// body at rest or moving uniformly, off by a window^2 / 2 otherwise).
constexpr double kReferencePointTolerance = 1e-3;

Matrix3d rotation_about(const Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle == 0) return Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, rotation_vector / angle).toRotationMatrix();
}
}  // namespace

BodyCoupling::BodyCoupling(BodyWallMesh& mesh, Options options) : mesh_(mesh), options_(std::move(options)) {
  c0_ = mesh_.reference_point();
  if (options_.move) mesh_.install_movers();
  // fix ave/time averages over the N steps that end at multiples of N.
  averaged_ = options_.send_forces && mesh_.step() % options_.substeps == 0;
  if (averaged_) mesh_.average_force_over(options_.substeps);
  if (options_.move || averaged_) mesh_.setup();
  if (options_.pose_file.empty()) return;
  file_ = std::fopen(options_.pose_file.c_str(), "w");
  if (!file_)
    throw UserError(
        fmt::format("participant '{}': cannot write the body pose file '{}': {}; give another "
                    "--body-pose-file, or none",
                    mesh_.context().participant, options_.pose_file, std::strerror(errno)));
  std::fprintf(file_,
               "window,t,x,y,z,q0,q1,q2,q3,node_x,node_y,node_z,fit_residual,offset_position,offset_angle,Fx,Fy,Fz,"
               "Tx,Ty,Tz\n");
}

BodyCoupling::~BodyCoupling() {
  if (file_) std::fclose(file_);
}

RigidPose BodyCoupling::measured(double& residual) const {
  return fit_pose(mesh_.start_nodes(), c0_, mesh_.nodes(), residual);
}

void BodyCoupling::start_window(const pfc::client::Participant& p, const pfc::client::Window& w) {
  sum_.fill(0);
  summed_ = 0;
  PFC_ASSERT(!averaged_ || mesh_.step() % options_.substeps == 0,
             "window {} starts at DEM step {}, not a multiple of its {} steps", w.index, mesh_.step(),
             options_.substeps);
  const double* k = nullptr;
  if (options_.move) {
    const auto& ctx = mesh_.context();
    if (!p.has(BodyKinematics::name) || p.read(BodyKinematics::name).header->sync_point != w.index)
      throw UserError(fmt::format(
          "participant '{}': no {} of window {} (t = {:.9g} s) arrived before its DEM steps: the mesh `{}` must "
          "move to the body's pose at the window's end, so the body goes before the DEM: put the body's "
          "participant before '{}' in scheme.order of the case file (serial_staggered)",
          ctx.participant, BodyKinematics::name, w.index, w.time, ctx.fix, ctx.participant));
    const auto view = p.read(BodyKinematics::name);
    if (view.count() != BodyKinematics::width)
      throw UserError(fmt::format("participant '{}': {} of window {} holds {} values, not {} (protocols/fields.md)",
                                  ctx.participant, BodyKinematics::name, w.index, view.count(), BodyKinematics::width));
    k = view.f64();
    for (std::size_t i = 0; i < BodyKinematics::width; ++i)
      if (!std::isfinite(k[i]))
        throw UserError(
            fmt::format("participant '{}': {} of window {} holds {} in {}: check the body's participant "
                        "and its log",
                        ctx.participant, BodyKinematics::name, w.index, k[i], BodyKinematics::columns[i]));
  }
  if (!started_) start(p, w, k);
  if (!options_.move) return;
  const Vector3d x(k[BodyKinematics::x], k[BodyKinematics::y], k[BodyKinematics::z]);
  const Matrix3d R =
      Quaterniond(k[BodyKinematics::q0], k[BodyKinematics::q1], k[BodyKinematics::q2], k[BodyKinematics::q3])
          .normalized()
          .toRotationMatrix();
  target_.c = x;
  target_.R = R * body_start_.transpose();
  double residual = 0;
  mesh_.set_rates(rates_between(measured(residual), target_, options_.substeps, options_.dem_dt));
}

void BodyCoupling::start(const pfc::client::Participant& p, const pfc::client::Window& w, const double* k) {
  started_ = true;
  if (options_.move) {
    const auto& ctx = mesh_.context();
    const Vector3d x(k[BodyKinematics::x], k[BodyKinematics::y], k[BodyKinematics::z]);
    const Vector3d v(k[BodyKinematics::vx], k[BodyKinematics::vy], k[BodyKinematics::vz]);
    const Vector3d omega(k[BodyKinematics::wx], k[BodyKinematics::wy], k[BodyKinematics::wz]);
    const Matrix3d R =
        Quaterniond(k[BodyKinematics::q0], k[BodyKinematics::q1], k[BodyKinematics::q2], k[BodyKinematics::q3])
            .normalized()
            .toRotationMatrix();
    body_start_ = rotation_about(-omega * w.length) * R;
    const Vector3d x0 = x - v * w.length;
    const double tolerance = kReferencePointTolerance * mesh_.size();
    if ((c0_ - x0).norm() > tolerance)
      throw UserError(fmt::format(
          "participant '{}': the body mesh `{}` ({} in {}) has its reference point at {:.9g} {:.9g} {:.9g} m, but "
          "the body's centre of mass at the start is {:.9g} {:.9g} {:.9g} m (its position at the end of window 0 "
          "less velocity x window, as received in {} from participant of the body), {:.3g} m away (tolerance {:.3g} "
          "m, 1e-3 of the mesh's size): set `reference_point {:.9g} {:.9g} {:.9g}` in that line, and place the STL "
          "{} so that the body's centre of mass is there; or correct the body's position in its input",
          ctx.participant, ctx.fix, ctx.where, ctx.script, c0_.x(), c0_.y(), c0_.z(), x0.x(), x0.y(), x0.z(),
          BodyKinematics::name, (c0_ - x0).norm(), tolerance, x0.x(), x0.y(), x0.z(), ctx.stl));
  }
  (void)p;
  RigidPose start;
  start.c = c0_;
  write_row(-1, w.time, start, 0, {});
}

void BodyCoupling::after_step() {
  const auto f = mesh_.force_and_torque();
  for (std::size_t i = 0; i < 6; ++i) sum_[i] += f[i];
  ++summed_;
}

std::array<double, 6> BodyCoupling::finish_window(const pfc::client::Window& w) {
  std::array<double, 6> mean{};
  if (averaged_)
    mean = mesh_.mean_force_and_torque();
  else if (summed_ > 0)
    for (std::size_t i = 0; i < 6; ++i) mean[i] = sum_[i] / summed_;
  double residual = 0;
  const RigidPose pose = measured(residual);
  if (options_.move) {
    const double offset =
        std::max((pose.c - target_.c).norm(), rotation_angle(pose.R * target_.R.transpose()) * mesh_.size());
    largest_offset_ = std::max(largest_offset_, offset);
  }
  write_row(static_cast<long long>(w.index), w.time + w.length, pose, residual, mean);
  return mean;
}

void BodyCoupling::write_row(long long window, double time, const RigidPose& pose, double residual,
                             const std::array<double, 6>& sent) {
  if (!file_) return;
  // The reference point as LIGGGHTS moved it, the orientation of the body the
  // mesh's nodes give, and the first node as LIGGGHTS holds it.
  const Vector3d ref = mesh_.reference_point();
  const Quaterniond q(Matrix3d(pose.R * body_start_));
  const Vector3d node = mesh_.nodes().front();
  const double offset_position = options_.move && window >= 0 ? (pose.c - target_.c).norm() : 0.0;
  const double offset_angle = options_.move && window >= 0 ? rotation_angle(pose.R * target_.R.transpose()) : 0.0;
  std::fprintf(file_,
               "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3e,%.3e,%.3e,%.17g,%.17g,"
               "%.17g,%.17g,%.17g,%.17g\n",
               window, time, ref.x(), ref.y(), ref.z(), q.w(), q.x(), q.y(), q.z(), node.x(), node.y(), node.z(),
               residual, offset_position, offset_angle, sent[0], sent[1], sent[2], sent[3], sent[4], sent[5]);
}

}  // namespace pfc::dem
