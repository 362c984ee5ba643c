#pragma once
// Inside or outside a closed triangulated surface (the body's wall mesh): by
// the winding number, the sum of the solid angles of the triangles seen from
// the point over 4 pi (Van Oosterom and Strackee's formula for each). It is
// +-1 inside and 0 outside whatever the orientation of the normals, and needs
// no ray that could graze an edge.
#include <array>
#include <vector>

#include "rigid_motion.hpp"

namespace pfc::dem {

using Triangle = std::array<Vector3d, 3>;

// The edges not shared by exactly two triangles (vertices with equal
// coordinates are one vertex); 0 for a closed surface.
std::size_t open_edges(const std::vector<Triangle>& triangles);

class ClosedSurface {
 public:
  explicit ClosedSurface(std::vector<Triangle> triangles);
  // The point lies inside (|winding number| > 1/2). Points on the surface may go either way.
  bool contains(const Vector3d& p) const;
  const Vector3d& lo() const { return lo_; }  // bounding box
  const Vector3d& hi() const { return hi_; }

 private:
  std::vector<Triangle> triangles_;
  Vector3d lo_, hi_;
};

}  // namespace pfc::dem
