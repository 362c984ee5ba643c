#include "pfc/rigidbody/constraint.hpp"

namespace pfc::rigidbody {

Matrix3d Constraint::translation_projector() const {
  switch (type) {
    case ConstraintType::free: return Matrix3d::Identity();
    case ConstraintType::planar: return Matrix3d::Identity() - normal * normal.transpose();
    case ConstraintType::line: return direction * direction.transpose();
    case ConstraintType::fixed:
    case ConstraintType::prescribed: break;
  }
  return Matrix3d::Zero();
}

RotationFreedom Constraint::rotation() const {
  switch (type) {
    case ConstraintType::free: return RotationFreedom::free;
    case ConstraintType::planar: return RotationFreedom::about_axis;
    default: return RotationFreedom::none;
  }
}

void Constraint::project_velocities(RigidState& s) const {
  s.v = translation_projector() * s.v;
  switch (rotation()) {
    case RotationFreedom::free: break;
    case RotationFreedom::about_axis: s.w = normal * normal.dot(s.w); break;
    case RotationFreedom::none: s.w.setZero(); break;
  }
}

RigidState Constraint::prescribed_state(double t, const Quaterniond& q0) const {
  RigidState s;
  for (int i = 0; i < 3; ++i) {
    s.x[i] = prescribed->position[static_cast<std::size_t>(i)].value(t);
    s.v[i] = prescribed->position[static_cast<std::size_t>(i)].derivative(t);
  }
  const Vector3d& axis = prescribed->axis;
  s.q = (Quaterniond(Eigen::AngleAxisd(prescribed->angle.value(t), axis)) * q0).normalized();
  s.w = prescribed->angle.derivative(t) * axis;
  return s;
}

const char* constraint_name(ConstraintType type) {
  switch (type) {
    case ConstraintType::free: return "free";
    case ConstraintType::fixed: return "fixed";
    case ConstraintType::planar: return "planar";
    case ConstraintType::line: return "line";
    case ConstraintType::prescribed: return "prescribed";
  }
  return "?";
}

std::optional<ConstraintType> constraint_from_name(const std::string& name) {
  for (auto t : {ConstraintType::free, ConstraintType::fixed, ConstraintType::planar, ConstraintType::line,
                 ConstraintType::prescribed})
    if (name == constraint_name(t)) return t;
  return std::nullopt;
}

}  // namespace pfc::rigidbody
