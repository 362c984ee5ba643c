#include "pfc/rigidbody/lubrication.hpp"

#include <algorithm>

namespace pfc::rigidbody {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

double Lubrication::coefficient(double radius, double gap) const {
  if (!enabled() || gap >= below_gap) return 0;
  const double h = std::max(gap, min_gap);
  return 6 * kPi * viscosity * radius * radius * (1 / h - 1 / below_gap);
}

Vector3d Lubrication::force(double radius, double gap, double normal_velocity, const Vector3d& normal) const {
  return -coefficient(radius, gap) * normal_velocity * normal;
}

}  // namespace pfc::rigidbody
