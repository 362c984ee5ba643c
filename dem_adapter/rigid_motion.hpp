#pragma once
// The rigid motion of the body's wall mesh: where it is (fitted to its nodes)
// and the constant rates that carry it to a target pose over one window with
// LIGGGHTS' movers (fix move/mesh: linear/variable, then rotate/variable about
// x, then y, then z, each step; docs/dem-adapter.md, "The body as a moving wall").
#include <Eigen/Dense>
#include <vector>

namespace pfc::dem {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// A rigid pose: the body point `c` (the centre of mass) and the rotation R
// that takes the mesh from its pose in the script to now (nodes: c + R (p0 - c0)).
struct RigidPose {
  Vector3d c = Vector3d::Zero();
  Matrix3d R = Matrix3d::Identity();
};

// The rigid pose that best maps `start` (the nodes as the script placed them,
// body point c0) onto `now`, by least squares (Kabsch: SVD of the covariance).
// `residual` receives the largest distance of a node from the fitted pose [m]:
// round-off for a mesh that moved rigidly.
RigidPose fit_pose(const std::vector<Vector3d>& start, const Vector3d& c0, const std::vector<Vector3d>& now,
                   double& residual);

// Rates for one window of `steps` DEM steps of `dt`: the translation velocity
// and the three angular rates (about world x, y, z, applied in that order each
// step, about the moving body point) that take `from` exactly to `to`. Each
// step's rotation is the window's relative rotation to the power 1/steps, split
// into Rz(c) Ry(b) Rx(a): constant rates make its steps-th power the target.
struct WindowRates {
  Vector3d v = Vector3d::Zero();      // [m/s]
  Vector3d omega = Vector3d::Zero();  // rates of the x, y and z rotations [rad/s]
};
WindowRates rates_between(const RigidPose& from, const RigidPose& to, int steps, double dt);

// The rotation angle of R [rad], in [0, pi].
double rotation_angle(const Matrix3d& R);

}  // namespace pfc::dem
