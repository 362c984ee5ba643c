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
  PFC_ASSERT(!(options_.move && options_.hosted), "the body mesh {} both follows a body and hosts it",
             mesh_.context().fix);
  if (!options_.hosted) options_.chunk_steps = options_.substeps;
  PFC_ASSERT(options_.chunk_steps > 0 && options_.substeps % options_.chunk_steps == 0,
             "{} DEM steps per chunk do not divide the window's {}", options_.chunk_steps, options_.substeps);
  if (options_.move || options_.hosted) mesh_.install_movers();
  // fix ave/time averages over the N steps that end at multiples of N.
  averaged_ = measures_forces() && mesh_.step() % options_.chunk_steps == 0;
  if (averaged_) mesh_.average_force_over(options_.chunk_steps);
  if (options_.move || options_.hosted || averaged_) mesh_.setup();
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
  PFC_ASSERT(!averaged_ || mesh_.step() % options_.chunk_steps == 0,
             "window {} starts at DEM step {}, not a multiple of its chunks' {} steps", w.index, mesh_.step(),
             options_.chunk_steps);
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
    const Vector3d x(k[BodyKinematics::x], k[BodyKinematics::y], k[BodyKinematics::z]);
    const Vector3d v(k[BodyKinematics::vx], k[BodyKinematics::vy], k[BodyKinematics::vz]);
    const Vector3d omega(k[BodyKinematics::wx], k[BodyKinematics::wy], k[BodyKinematics::wz]);
    const Matrix3d R =
        Quaterniond(k[BodyKinematics::q0], k[BodyKinematics::q1], k[BodyKinematics::q2], k[BodyKinematics::q3])
            .normalized()
            .toRotationMatrix();
    body_start_ = rotation_about(-omega * w.length) * R;
    const Vector3d x0 = x - v * w.length;
    check_reference_point(x0, "",
                          fmt::format(" (its position at the end of window 0 less velocity x window, as received in "
                                      "{} from participant of the body)",
                                      BodyKinematics::name));
  }
  (void)p;
  RigidPose start;
  start.c = c0_;
  write_row(-1, w.time, start, 0, {});
}

void BodyCoupling::start_hosted(const Vector3d& x, const Quaterniond& q) {
  PFC_ASSERT(options_.hosted && !started_, "start_hosted on mesh {}", mesh_.context().fix);
  body_start_ = q.normalized().toRotationMatrix();
  check_reference_point(x, " (its input file, --body-dynamics)", "");
}

// `before` and `after` say, around the position, where the centre of mass came from.
void BodyCoupling::check_reference_point(const Vector3d& x0, const std::string& before,
                                         const std::string& after) const {
  const auto& ctx = mesh_.context();
  const double tolerance = kReferencePointTolerance * mesh_.size();
  if ((c0_ - x0).norm() <= tolerance) return;
  throw UserError(fmt::format(
      "participant '{}': the body mesh `{}` ({} in {}) has its reference point at {:.9g} {:.9g} {:.9g} m, but "
      "the body's centre of mass at the start{} is {:.9g} {:.9g} {:.9g} m{}, {:.3g} m away (tolerance {:.3g} m, "
      "1e-3 of the mesh's size): set `reference_point {:.9g} {:.9g} {:.9g}` in that line, and place the STL {} so "
      "that the body's centre of mass is there; or correct the body's position in its input",
      ctx.participant, ctx.fix, ctx.where, ctx.script, c0_.x(), c0_.y(), c0_.z(), before, x0.x(), x0.y(), x0.z(), after,
      (c0_ - x0).norm(), tolerance, x0.x(), x0.y(), x0.z(), ctx.stl));
}

void BodyCoupling::move_to(const Vector3d& x, const Quaterniond& q, int steps) {
  PFC_ASSERT(options_.hosted, "move_to on mesh {}, which follows a body", mesh_.context().fix);
  target_.c = x;
  target_.R = q.normalized().toRotationMatrix() * body_start_.transpose();
  double residual = 0;
  mesh_.set_rates(rates_between(measured(residual), target_, steps, options_.dem_dt));
}

std::array<double, 6> BodyCoupling::finish_chunk(int steps) {
  std::array<double, 6> mean{};
  if (averaged_) {
    PFC_ASSERT(steps == options_.chunk_steps, "a chunk of {} steps, fix ave/time averages {}", steps,
               options_.chunk_steps);
    mean = mesh_.mean_force_and_torque();
  } else {
    PFC_ASSERT(chunk_summed_ == steps, "chunk of {} steps summed {}", steps, chunk_summed_);
    for (std::size_t i = 0; i < 6; ++i) mean[i] = chunk_sum_[i] / steps;
  }
  for (std::size_t i = 0; i < 6; ++i) sum_[i] += mean[i] * steps;
  summed_ += steps;
  chunk_sum_.fill(0);
  chunk_summed_ = 0;
  return mean;
}

void BodyCoupling::after_step() {
  // Hosted, the chunk's sum; finish_chunk adds it to the window's.
  const auto f = mesh_.force_and_torque();
  auto& sum = options_.hosted ? chunk_sum_ : sum_;
  for (std::size_t i = 0; i < 6; ++i) sum[i] += f[i];
  ++(options_.hosted ? chunk_summed_ : summed_);
}

std::array<double, 6> BodyCoupling::finish_window(const pfc::client::Window& w) {
  std::array<double, 6> mean{};
  if (options_.hosted) {
    // finish_chunk added each chunk's mean x its steps.
    PFC_ASSERT(summed_ == w.substeps, "window {}: {} of {} steps in the force's mean", w.index, summed_, w.substeps);
    for (std::size_t i = 0; i < 6; ++i) mean[i] = sum_[i] / summed_;
  } else if (averaged_) {
    mean = mesh_.mean_force_and_torque();
  } else if (summed_ > 0) {
    for (std::size_t i = 0; i < 6; ++i) mean[i] = sum_[i] / summed_;
  }
  double residual = 0;
  const RigidPose pose = measured(residual);
  if (options_.move || options_.hosted) {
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
  const bool follows = (options_.move || options_.hosted) && window >= 0;
  const double offset_position = follows ? (pose.c - target_.c).norm() : 0.0;
  const double offset_angle = follows ? rotation_angle(pose.R * target_.R.transpose()) : 0.0;
  std::fprintf(file_,
               "%lld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.3e,%.3e,%.3e,%.17g,%.17g,"
               "%.17g,%.17g,%.17g,%.17g\n",
               window, time, ref.x(), ref.y(), ref.z(), q.w(), q.x(), q.y(), q.z(), node.x(), node.y(), node.z(),
               residual, offset_position, offset_angle, sent[0], sent[1], sent[2], sent[3], sent[4], sent[5]);
}

}  // namespace pfc::dem
