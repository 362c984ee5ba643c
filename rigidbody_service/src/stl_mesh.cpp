#include "pfc/rigidbody/stl_mesh.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <tuple>

#include "pfc/core/user_error.hpp"

namespace pfc::rigidbody {

namespace {

// Welds equal coordinates into one vertex: STL repeats every vertex per triangle.
class Welder {
 public:
  explicit Welder(TriangleMesh& mesh) : mesh_(mesh) {}
  int index(const Vector3d& p) {
    const auto key = std::make_tuple(p.x(), p.y(), p.z());
    const auto [it, inserted] = ids_.emplace(key, static_cast<int>(mesh_.vertices.size()));
    if (inserted) mesh_.vertices.push_back(p);
    return it->second;
  }

 private:
  TriangleMesh& mesh_;
  std::map<std::tuple<double, double, double>, int> ids_;
};

TriangleMesh read_binary(const std::string& bytes) {
  TriangleMesh mesh;
  Welder weld(mesh);
  std::uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  for (std::uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<std::size_t>(t);
    std::array<int, 3> tri{};
    for (int k = 0; k < 3; ++k) {
      float c[3];
      std::memcpy(c, rec + 12 + 12 * k, 12);
      tri[static_cast<std::size_t>(k)] = weld.index(Vector3d(c[0], c[1], c[2]));
    }
    mesh.triangles.push_back(tri);
  }
  return mesh;
}

TriangleMesh read_ascii(const std::string& bytes, const std::string& path) {
  TriangleMesh mesh;
  Welder weld(mesh);
  std::istringstream in(bytes);
  std::string word;
  std::array<int, 3> tri{};
  int corner = 0;
  while (in >> word) {
    if (word != "vertex") continue;
    Vector3d p;
    if (!(in >> p.x() >> p.y() >> p.z()))
      throw UserError(fmt::format("{}: a 'vertex' without three numbers: the ASCII STL is damaged", path));
    tri[static_cast<std::size_t>(corner++)] = weld.index(p);
    if (corner == 3) {
      mesh.triangles.push_back(tri);
      corner = 0;
    }
  }
  if (corner != 0) throw UserError(fmt::format("{}: the last facet has {} vertices, not 3", path, corner));
  return mesh;
}

}  // namespace

TriangleMesh read_stl(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UserError(fmt::format("{}: cannot read the STL file (body.file): check the path", path));
  std::ostringstream s;
  s << in.rdbuf();
  const std::string bytes = s.str();
  bool binary = false;
  if (bytes.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    binary = bytes.size() == 84 + 50 * static_cast<std::size_t>(n);
  }
  if (!binary && bytes.compare(0, 5, "solid") != 0)
    throw UserError(fmt::format(
        "{}: neither an ASCII STL (starting with 'solid') nor a binary one (84 + 50 bytes per triangle)", path));
  TriangleMesh mesh = binary ? read_binary(bytes) : read_ascii(bytes, path);
  if (mesh.triangles.empty()) throw UserError(fmt::format("{}: the STL file holds no triangle", path));
  return mesh;
}

void require_closed(const TriangleMesh& mesh, const std::string& what) {
  // Each edge of a closed, consistently oriented surface is used once in each direction.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) ++directed[{t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]}];
  std::size_t open = 0, misoriented = 0;
  for (const auto& [edge, count] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    const int reverse = back == directed.end() ? 0 : back->second;
    if (edge.first < edge.second || reverse == 0) {
      if (count + reverse != 2)
        ++open;
      else if (count != 1)
        ++misoriented;
    }
  }
  if (open > 0)
    throw UserError(fmt::format(
        "{}: the surface is not closed: {} edge{} not shared by exactly two triangles; the solid's volume and "
        "inertia need a closed (watertight) surface: repair the STL (e.g. close its holes in a mesh editor)",
        what, open, open == 1 ? " is" : "s are"));
  if (misoriented > 0)
    throw UserError(fmt::format(
        "{}: {} edge{} joined by two triangles of the same orientation: make the normals of all triangles point "
        "outward (or all inward)",
        what, misoriented, misoriented == 1 ? " is" : "s are"));
}

MassProperties solid_mass(const TriangleMesh& mesh, double density, const std::string& what) {
  require_closed(mesh, what);
  // Signed tetrahedra (origin, a, b, c): volume a.(b x c)/6, centroid (a+b+c)/4,
  // second moment V/20 (a a' + b b' + c c' + s s'), s = a + b + c.
  // Coordinates relative to a vertex of the mesh keep round-off small.
  const Vector3d o = mesh.vertices.front();
  double volume = 0;
  Vector3d first = Vector3d::Zero();
  Matrix3d second = Matrix3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[static_cast<std::size_t>(t[0])] - o;
    const Vector3d b = mesh.vertices[static_cast<std::size_t>(t[1])] - o;
    const Vector3d c = mesh.vertices[static_cast<std::size_t>(t[2])] - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Vector3d s = a + b + c;
    volume += v;
    first += v * s / 4.0;
    second += v / 20.0 * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  if (volume < 0) {  // inward normals
    volume = -volume;
    first = -first;
    second = -second;
  }
  if (!(volume > 0)) throw UserError(fmt::format("{}: the surface encloses no volume", what));
  const Vector3d centre = first / volume;
  const Matrix3d about_centre = second - volume * centre * centre.transpose();
  const Matrix3d inertia = density * (about_centre.trace() * Matrix3d::Identity() - about_centre);
  return from_inertia_tensor(inertia, volume, density * volume, centre + o, what);
}

void write_stl(const TriangleMesh& mesh, const std::string& path, bool binary) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw UserError(fmt::format("{}: cannot write", path));
  auto corner = [&](const std::array<int, 3>& t, int k) {
    return mesh.vertices[static_cast<std::size_t>(t[static_cast<std::size_t>(k)])];
  };
  if (binary) {
    char header[80] = "pfc rigidbody_service binary STL";
    out.write(header, 80);
    const auto n = static_cast<std::uint32_t>(mesh.triangles.size());
    out.write(reinterpret_cast<const char*>(&n), 4);
    for (const auto& t : mesh.triangles) {
      const Vector3d normal = (corner(t, 1) - corner(t, 0)).cross(corner(t, 2) - corner(t, 0)).normalized();
      float rec[12];
      for (int k = 0; k < 3; ++k) rec[k] = static_cast<float>(normal[k]);
      for (int v = 0; v < 3; ++v)
        for (int k = 0; k < 3; ++k) rec[3 + 3 * v + k] = static_cast<float>(corner(t, v)[k]);
      out.write(reinterpret_cast<const char*>(rec), sizeof rec);
      const std::uint16_t attributes = 0;
      out.write(reinterpret_cast<const char*>(&attributes), 2);
    }
    return;
  }
  out << "solid pfc\n";
  out.precision(17);
  for (const auto& t : mesh.triangles) {
    const Vector3d normal = (corner(t, 1) - corner(t, 0)).cross(corner(t, 2) - corner(t, 0)).normalized();
    out << "  facet normal " << normal.x() << ' ' << normal.y() << ' ' << normal.z() << "\n    outer loop\n";
    for (int v = 0; v < 3; ++v)
      out << "      vertex " << corner(t, v).x() << ' ' << corner(t, v).y() << ' ' << corner(t, v).z() << '\n';
    out << "    endloop\n  endfacet\n";
  }
  out << "endsolid pfc\n";
}

}  // namespace pfc::rigidbody
