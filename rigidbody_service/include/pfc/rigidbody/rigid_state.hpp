#pragma once
// The state of one rigid body and the force and torque acting on it. SI units;
// vectors in the world frame unless a name says otherwise.
#include <Eigen/Dense>
#include <Eigen/Geometry>

namespace pfc::rigidbody {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

struct RigidState {
  Vector3d x = Vector3d::Zero();            // centre of mass [m]
  Quaterniond q = Quaterniond::Identity();  // unit, body (principal) frame to world
  Vector3d v = Vector3d::Zero();            // velocity of the centre of mass [m/s]
  Vector3d w = Vector3d::Zero();            // angular velocity [rad/s]
};

// Force [N] and torque about the centre of mass [N m].
struct Wrench {
  Vector3d force = Vector3d::Zero();
  Vector3d torque = Vector3d::Zero();
  Wrench& operator+=(const Wrench& o) {
    force += o.force;
    torque += o.torque;
    return *this;
  }
};

}  // namespace pfc::rigidbody
