#pragma once
// A closed triangulated surface read from an STL file (ASCII or binary, in
// metres), and the volume, centre of mass and inertia of the homogeneous solid
// it bounds, by the divergence theorem: the solid is a sum of signed
// tetrahedra between the origin and each triangle.
#include <array>
#include <string>
#include <vector>

#include "pfc/rigidbody/mass_properties.hpp"

namespace pfc::rigidbody {

struct TriangleMesh {
  std::vector<Vector3d> vertices;             // welded: equal coordinates are one vertex
  std::vector<std::array<int, 3>> triangles;  // vertex indices, in the file's order
};

// Reads `path`; ASCII when the file starts with "solid" and its size is not the
// one a binary file of its stated triangle count has. Throws pfc::UserError
// naming the file when it cannot be read or holds no triangle.
TriangleMesh read_stl(const std::string& path);

// Throws pfc::UserError naming `what` (the file) when the surface is not closed
// (an edge not shared by exactly two triangles: the count of such edges is in
// the message) or its triangles are not consistently oriented.
void require_closed(const TriangleMesh& mesh, const std::string& what);

// Mass properties of the solid the closed `mesh` bounds, of `density`
// [kg/m3]. Inward or outward normals both work (the sign of the volume is
// taken from the sum). Checks closedness and the inertia (from_inertia_tensor).
MassProperties solid_mass(const TriangleMesh& mesh, double density, const std::string& what);

// Writes a mesh as an STL file, ASCII or binary (for tests and examples).
void write_stl(const TriangleMesh& mesh, const std::string& path, bool binary);

}  // namespace pfc::rigidbody
