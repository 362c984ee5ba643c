#include "closed_surface.hpp"

#include <cmath>
#include <map>
#include <tuple>
#include <utility>

namespace pfc::dem {

std::size_t open_edges(const std::vector<Triangle>& triangles) {
  std::map<std::tuple<double, double, double>, int> ids;
  const auto id = [&](const Vector3d& p) {
    return ids.emplace(std::make_tuple(p.x(), p.y(), p.z()), static_cast<int>(ids.size())).first->second;
  };
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : triangles)
    for (int k = 0; k < 3; ++k) {
      const int a = id(t[static_cast<std::size_t>(k)]), b = id(t[static_cast<std::size_t>((k + 1) % 3)]);
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t open = 0;
  for (const auto& [edge, n] : uses)
    if (n != 2) ++open;
  return open;
}

ClosedSurface::ClosedSurface(std::vector<Triangle> triangles) : triangles_(std::move(triangles)) {
  lo_ = Vector3d::Constant(INFINITY);
  hi_ = Vector3d::Constant(-INFINITY);
  for (const auto& t : triangles_)
    for (const auto& p : t) {
      lo_ = lo_.cwiseMin(p);
      hi_ = hi_.cwiseMax(p);
    }
}

bool ClosedSurface::contains(const Vector3d& p) const {
  if ((p.array() < lo_.array()).any() || (p.array() > hi_.array()).any()) return false;
  constexpr double kPi = 3.14159265358979323846;
  double solid_angle = 0;
  for (const auto& t : triangles_) {
    const Vector3d a = t[0] - p, b = t[1] - p, c = t[2] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    solid_angle += 2 * std::atan2(numerator, denominator);
  }
  return std::abs(solid_angle) > 2 * kPi;  // winding number above 1/2
}

}  // namespace pfc::dem
