#include "rigid_motion.hpp"

#include <algorithm>
#include <cmath>

#include "pfc/core/assert.hpp"

namespace pfc::dem {

RigidPose fit_pose(const std::vector<Vector3d>& start, const Vector3d& c0, const std::vector<Vector3d>& now,
                   double& residual) {
  PFC_ASSERT(start.size() == now.size() && !start.empty(), "fit_pose: {} start nodes, {} now", start.size(),
             now.size());
  Vector3d m0 = Vector3d::Zero(), m = Vector3d::Zero();
  for (std::size_t i = 0; i < start.size(); ++i) {
    m0 += start[i];
    m += now[i];
  }
  m0 /= static_cast<double>(start.size());
  m /= static_cast<double>(now.size());
  Matrix3d H = Matrix3d::Zero();
  for (std::size_t i = 0; i < start.size(); ++i) H += (start[i] - m0) * (now[i] - m).transpose();
  Eigen::JacobiSVD<Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d D = Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  RigidPose pose;
  pose.R = svd.matrixV() * D * svd.matrixU().transpose();
  // The centroids map onto each other; the body point follows.
  pose.c = m - pose.R * (m0 - c0);
  residual = 0;
  for (std::size_t i = 0; i < start.size(); ++i)
    residual = std::max(residual, (pose.c + pose.R * (start[i] - c0) - now[i]).norm());
  return pose;
}

WindowRates rates_between(const RigidPose& from, const RigidPose& to, int steps, double dt) {
  PFC_ASSERT(steps >= 1 && dt > 0, "rates_between: {} steps of {} s", steps, dt);
  WindowRates r;
  const double window = steps * dt;
  r.v = (to.c - from.c) / window;
  // The relative rotation of the window, and its steps-th root (same axis,
  // angle / steps): the rotation of one step.
  const Eigen::AngleAxisd relative(Matrix3d(to.R * from.R.transpose()));
  const Matrix3d S = Eigen::AngleAxisd(relative.angle() / steps, relative.axis()).toRotationMatrix();
  // S = Rz(c) Ry(b) Rx(a): the x mover acts first in the step, then y, then z.
  const double a = std::atan2(S(2, 1), S(2, 2));
  const double b = std::asin(std::clamp(-S(2, 0), -1.0, 1.0));
  const double c = std::atan2(S(1, 0), S(0, 0));
  r.omega = Vector3d(a, b, c) / dt;
  return r;
}

double rotation_angle(const Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

}  // namespace pfc::dem
