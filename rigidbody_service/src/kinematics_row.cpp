#include "pfc/rigidbody/kinematics_row.hpp"

namespace pfc::rigidbody {

std::array<double, protocol::fields::BodyKinematics::width> kinematics_row(const RigidState& s) {
  using K = protocol::fields::BodyKinematics;
  std::array<double, K::width> row{};
  row[K::x] = s.x.x();
  row[K::y] = s.x.y();
  row[K::z] = s.x.z();
  row[K::q0] = s.q.w();
  row[K::q1] = s.q.x();
  row[K::q2] = s.q.y();
  row[K::q3] = s.q.z();
  row[K::vx] = s.v.x();
  row[K::vy] = s.v.y();
  row[K::vz] = s.v.z();
  row[K::wx] = s.w.x();
  row[K::wy] = s.w.y();
  row[K::wz] = s.w.z();
  return row;
}

}  // namespace pfc::rigidbody
