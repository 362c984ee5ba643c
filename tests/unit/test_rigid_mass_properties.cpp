// Mass properties (rigidbody_service/include/pfc/rigidbody/mass_properties.hpp, stl_mesh.hpp):
// the analytic shapes, and the solid bounded by an STL surface against the
// analytic values of a box (exact: the surface is the box) and a sphere
// (the inscribed polyhedron: its volume and inertia fall short by the
// discretisation error, 2 (pi/n)^2 / 3 for the volume of a latitude-longitude
// mesh with n bands, bounded here). Both file formats; the errors for open
// surfaces and impossible inertias.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pfc/core/user_error.hpp"
#include "pfc/rigidbody/mass_properties.hpp"
#include "pfc/rigidbody/stl_mesh.hpp"

namespace {

using namespace pfc::rigidbody;
namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("pfc-rigid-" + std::to_string(::getpid()) + "-" + name);
}

// A box of edges `size`, centred at `centre`, turned by `turn`; outward normals.
TriangleMesh box_mesh(const Vector3d& size, const Vector3d& centre, const Quaterniond& turn) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i) {
    const Vector3d corner((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                          (i & 4 ? 0.5 : -0.5) * size.z());
    m.vertices.push_back(centre + turn * corner);
  }
  // Faces as quads (outward), split into two triangles each.
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    m.triangles.push_back({q[0], q[1], q[2]});
    m.triangles.push_back({q[0], q[2], q[3]});
  }
  return m;
}

// A latitude-longitude sphere: `bands` bands from pole to pole, 2 * bands
// around; vertices on the sphere.
TriangleMesh sphere_mesh(double radius, const Vector3d& centre, int bands) {
  TriangleMesh m;
  const int around = 2 * bands;
  m.vertices.push_back(centre + Vector3d(0, 0, radius));
  for (int i = 1; i < bands; ++i)
    for (int j = 0; j < around; ++j) {
      const double theta = kPi * i / bands, phi = 2 * kPi * j / around;
      m.vertices.push_back(centre + radius * Vector3d(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                                                      std::cos(theta)));
    }
  m.vertices.push_back(centre + Vector3d(0, 0, -radius));
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * around + (j % around); };
  for (int j = 0; j < around; ++j) {
    m.triangles.push_back({0, ring(1, j), ring(1, j + 1)});
    m.triangles.push_back({south, ring(bands - 1, j + 1), ring(bands - 1, j)});
  }
  for (int i = 1; i + 1 < bands; ++i)
    for (int j = 0; j < around; ++j) {
      m.triangles.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      m.triangles.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  return m;
}

TEST(RigidMassProperties, AnalyticShapes) {
  const MassProperties s = sphere_mass(0.1, 2699);
  EXPECT_NEAR(s.mass, 2699 * 4.0 / 3.0 * kPi * 1e-3, 1e-12);
  EXPECT_NEAR(s.principal_inertia.x(), 0.4 * s.mass * 0.01, 1e-14);
  const MassProperties c = cylinder_mass(0.1, 0.4, 1000);
  EXPECT_NEAR(c.mass, 1000 * kPi * 0.01 * 0.4, 1e-12);
  EXPECT_NEAR(c.principal_inertia.z(), 0.5 * c.mass * 0.01, 1e-14);
  EXPECT_NEAR(c.principal_inertia.x(), c.mass * (3 * 0.01 + 0.16) / 12, 1e-14);
  const MassProperties b = box_mass(Vector3d(1, 2, 3), 10);
  EXPECT_NEAR(b.mass, 60, 1e-12);
  EXPECT_NEAR(b.principal_inertia.x(), 60 * (4 + 9) / 12.0, 1e-12);
  EXPECT_NEAR(b.principal_inertia.z(), 60 * (1 + 4) / 12.0, 1e-12);
}

TEST(RigidMassProperties, ABoxMeshedAsStlGivesTheBoxExactlyInBothFormats) {
  const Vector3d size(0.1, 0.2, 0.3), centre(1.0, -2.0, 0.5);
  const Quaterniond turn(Eigen::AngleAxisd(0.7, Vector3d(1, 1, 0).normalized()));
  const MassProperties exact = box_mass(size, 1500);
  for (bool binary : {false, true}) {
    const fs::path file = temp(binary ? "box-bin.stl" : "box-ascii.stl");
    write_stl(box_mesh(size, centre, turn), file.string(), binary);
    const MassProperties m = solid_mass(read_stl(file.string()), 1500, file.string());
    const double tol = binary ? 1e-6 : 1e-12;  // binary STL stores floats
    EXPECT_NEAR(m.volume / exact.volume, 1, tol);
    EXPECT_NEAR((m.centre_in_shape - centre).norm(), 0, tol);
    // Principal moments (ascending) and the inertia tensor in the file's axes.
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.principal_inertia[i] / exact.principal_inertia[2 - i], 1, 10 * tol);
    const Matrix3d r = turn.toRotationMatrix();
    const Matrix3d expected = r * exact.inertia_in_shape() * r.transpose();
    EXPECT_LT((m.inertia_in_shape() - expected).norm() / expected.norm(), 10 * tol) << "binary " << binary;
    fs::remove(file);
  }
}

TEST(RigidMassProperties, ASphereMeshedAsStlIsWithinItsDiscretisationError) {
  const double r = 0.05;
  const Vector3d centre(0.2, 0.1, -0.3);
  const MassProperties exact = sphere_mass(r, 1000);
  double previous = 0;
  for (int bands : {16, 32, 64}) {
    const fs::path file = temp("sphere.stl");
    write_stl(sphere_mesh(r, centre, bands), file.string(), false);
    const MassProperties m = solid_mass(read_stl(file.string()), 1000, file.string());
    fs::remove(file);
    // An inscribed latitude-longitude polyhedron misses a volume fraction of
    // about (2/3)(pi/n)^2 (a chord's sagitta per band, averaged); 1.5 times that bounds it.
    const double bound = 1.5 * 2.0 / 3.0 * std::pow(kPi / bands, 2);
    const double dv = 1 - m.volume / exact.volume;
    std::printf("sphere STL with %d bands: volume short by %.3e (bound %.3e), inertia by %.3e\n", bands, dv, bound,
                1 - m.principal_inertia.x() / exact.principal_inertia.x());
    EXPECT_GT(dv, 0);
    EXPECT_LT(dv, bound);
    for (int i = 0; i < 3; ++i) EXPECT_LT(std::abs(1 - m.principal_inertia[i] / exact.principal_inertia[i]), 2 * bound);
    EXPECT_LT((m.centre_in_shape - centre).norm(), 1e-12);
    if (previous > 0) {
      EXPECT_NEAR(previous / dv, 4.0, 0.2) << "second-order convergence of the volume";
    }
    previous = dv;
  }
}

TEST(RigidMassProperties, InwardNormalsGiveTheSameSolid) {
  TriangleMesh mesh = box_mesh(Vector3d(1, 2, 3), Vector3d::Zero(), Quaterniond::Identity());
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  const MassProperties m = solid_mass(mesh, 1, "inward.stl");
  EXPECT_NEAR(m.volume, 6, 1e-12);
}

TEST(RigidMassProperties, AnOpenSurfaceIsAnErrorNamingTheFileAndItsOpenEdges) {
  TriangleMesh mesh = box_mesh(Vector3d(1, 2, 3), Vector3d::Zero(), Quaterniond::Identity());
  mesh.triangles.pop_back();  // a hole: one triangle missing, three open edges
  const fs::path file = temp("open.stl");
  write_stl(mesh, file.string(), true);
  try {
    solid_mass(read_stl(file.string()), 1000, file.string());
    FAIL() << "an open surface was accepted";
  } catch (const pfc::UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("not closed: 3 edges are not shared by exactly two triangles"), std::string::npos) << msg;
  }
  fs::remove(file);
}

TEST(RigidMassProperties, InconsistentNormalsAreAnError) {
  TriangleMesh mesh = box_mesh(Vector3d(1, 2, 3), Vector3d::Zero(), Quaterniond::Identity());
  std::swap(mesh.triangles[0][1], mesh.triangles[0][2]);
  EXPECT_THROW(solid_mass(mesh, 1, "flipped.stl"), pfc::UserError);
}

TEST(RigidMassProperties, AnInertiaThatNoSolidHasIsAnError) {
  for (const Vector3d& moments : {Vector3d(1, 1, -0.1), Vector3d(1, 1, 0), Vector3d(1, 1, 3)}) {
    try {
      from_inertia_tensor(moments.asDiagonal(), 1, 1, Vector3d::Zero(), "body.yaml: body");
      FAIL() << "moments " << moments.transpose() << " accepted";
    } catch (const pfc::UserError& e) {
      EXPECT_NE(std::string(e.what()).find("body.yaml: body: the inertia tensor is not that of a solid"),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(RigidMassProperties, AFileThatIsNoStlIsAnError) {
  const fs::path file = temp("text.stl");
  std::ofstream(file) << "hello";
  EXPECT_THROW(read_stl(file.string()), pfc::UserError);
  fs::remove(file);
  EXPECT_THROW(read_stl(file.string()), pfc::UserError);
}

}  // namespace
