// pfcFluidFoam carrying a moving rigid body (cases/body_prescribed_motion): a
// cube of side 4 mm moving down at 10 mm/s through a fluid at rest (mu 1 Pa s,
// Re 0.04) on a quarter domain with two symmetry planes, the mesh moved by
// pfcBodyStretch. The body participant is a prescribed motion played by this
// test binary (PrescribedBody.DISABLED_SendsPoseOfConstantVelocity, started by
// `pfc run` from the case file), through the real coupler and pfc_client.
// Checked: the body patch's points follow the pose exactly, continuity holds to
// solver tolerance on the moving mesh, the traction is the whole cube's
// (mirror images summed), its buoyancy Archimedes' and its drag Stokes' with
// the confinement of the box, and the same drag as on a static mesh in the
// body's frame and as OpenFOAM's pimpleFoam there; freezing near a wall, mesh
// limits and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pfc/client/participant.hpp"
#include "pfc/protocol/fields.hpp"
#include "solver_test_support.hpp"

namespace fs = std::filesystem;
using pfc::protocol::fields::BodyKinematics;
using pfc::protocol::fields::BodyTraction;
using pfc::test::edit;
using pfc::test::read_csv;
using pfc::test::read_file;
using pfc::test::run_pfc;

namespace {

// The case's geometry and fluid (cases/body_prescribed_motion/README.md).
constexpr double kHalfSide = 0.002;  // [m] the cube's half side
constexpr double kCentreZ = 0.03;    // [m] its centre at t = 0
constexpr double kBoxHalfWidth = 0.02, kBoxHeight = 0.06;
constexpr double kRho = 1000, kNu = 1e-3, kG = 9.81;
constexpr double kPi = 3.14159265358979323846;

struct Vec {
  double x = 0, y = 0, z = 0;
};

Vec parse_vec(const char* text, const char* what) {
  Vec v;
  if (!text || std::sscanf(text, "%lf %lf %lf", &v.x, &v.y, &v.z) != 3)
    throw std::runtime_error(std::string(what) + ": expected three numbers, got '" + (text ? text : "") + "'");
  return v;
}

// The points of an OpenFOAM ascii pointField file (polyMesh/points).
std::vector<Vec> read_points(const fs::path& file) {
  const std::string text = read_file(file);
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(R"(\n(\d+)\s*\n\()")))
    throw std::runtime_error(file.string() + ": no point list");
  const std::size_t n = std::stoul(m[1].str());
  std::vector<Vec> points;
  points.reserve(n);
  std::istringstream in(text.substr(static_cast<std::size_t>(m.position(0) + m.length(0))));
  for (std::size_t i = 0; i < n; ++i) {
    char open = 0, close = 0;
    Vec p;
    in >> open >> p.x >> p.y >> p.z >> close;
    if (!in || open != '(' || close != ')')
      throw std::runtime_error(file.string() + ": bad point " + std::to_string(i));
    points.push_back(p);
  }
  return points;
}

fs::path copy_body_case(const std::string& tag) { return pfc::test::copy_case("body_prescribed_motion", tag); }

// The run's time folders that hold a moved mesh, with their time.
std::vector<std::pair<double, fs::path>> moved_meshes(const fs::path& fluid) {
  std::vector<std::pair<double, fs::path>> out;
  for (const auto& e : fs::directory_iterator(fluid)) {
    char* end = nullptr;
    const std::string name = e.path().filename().string();
    const double t = std::strtod(name.c_str(), &end);
    if (end && *end == 0 && t > 0 && fs::exists(e.path() / "polyMesh/points")) out.emplace_back(t, e.path());
  }
  return out;
}

// The case with `pfcBodyStretchCoeffs { COEFFS }` appended to its
// dynamicMeshDict stops with an error containing `message`.
void expect_stretch_coeffs_refused(const std::string& tag, const std::string& coeffs, const std::string& message) {
  const fs::path dir = copy_body_case(tag);
  std::ofstream(dir / "fluid/constant/dynamicMeshDict", std::ios::app) << "pfcBodyStretchCoeffs { " << coeffs << " }\n";
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
}

double max_of(const std::vector<double>& v) {
  double m = -INFINITY;
  for (double x : v) m = std::max(m, x);
  return m;
}

// Stokes drag of a cube of volume V moving at U: 3 pi mu U d_n K with d_n the
// diameter of the sphere of equal volume and K = 1.08 the cube's dynamic shape
// factor (Hinds, Aerosol Technology, 2nd ed., Table 3.2), times the wall
// correction of Haberman & Sayre (1958) for that sphere on the axis of a
// cylinder of the box's half width.
double confined_cube_drag(double U) {
  const double volume = std::pow(2 * kHalfSide, 3);
  const double d_n = std::cbrt(6 * volume / kPi);
  const double unbounded = 3 * kPi * kRho * kNu * U * d_n * 1.08;
  const double l = d_n / 2 / kBoxHalfWidth;
  const double wall = (1 - 0.75857 * std::pow(l, 5)) /
                      (1 - 2.1050 * l + 2.0865 * std::pow(l, 3) - 1.7068 * std::pow(l, 5) + 0.72603 * std::pow(l, 6));
  return unbounded * wall;
}

}  // namespace

// The prescribed body: in window k it sends the pose at the window's end
// (protocols/fields.md timing), x(t) = centre + velocity t, no rotation, and writes the
// traction it receives to body_traction_received.csv. Run by `pfc run` only
// (the case file starts this test binary with this filter).
TEST(PrescribedBody, DISABLED_SendsPoseOfConstantVelocity) {
  const Vec c = parse_vec(std::getenv("PFC_TEST_BODY_CENTRE"), "PFC_TEST_BODY_CENTRE");
  const Vec v = parse_vec(std::getenv("PFC_TEST_BODY_VELOCITY"), "PFC_TEST_BODY_VELOCITY");
  const char* omega = std::getenv("PFC_TEST_BODY_OMEGA");
  const Vec spin = omega ? parse_vec(omega, "PFC_TEST_BODY_OMEGA") : Vec{};
  pfc::client::Participant body("body", {BodyKinematics::name}, {BodyTraction::name});
  std::ofstream received("body_traction_received.csv");
  received << "window,Fx,Fy,Fz,Tx,Ty,Tz\n";
  received.precision(12);
  pfc::client::Window w;
  while (body.next_window(w)) {
    if (body.has(BodyTraction::name)) {
      const auto t = body.read(BodyTraction::name);
      ASSERT_EQ(t.count(), BodyTraction::width);
      received << t.header->sync_point;
      for (std::size_t i = 0; i < BodyTraction::width; ++i) received << "," << t.f64()[i];
      received << "\n" << std::flush;
    }
    for (int s = 0; s < w.substeps; ++s) body.heartbeat();
    const double t = w.time + w.length;
    double k[BodyKinematics::width] = {};
    k[BodyKinematics::x] = c.x + v.x * t;
    k[BodyKinematics::y] = c.y + v.y * t;
    k[BodyKinematics::z] = c.z + v.z * t;
    k[BodyKinematics::q0] = 1;
    k[BodyKinematics::vx] = v.x;
    k[BodyKinematics::vy] = v.y;
    k[BodyKinematics::vz] = v.z;
    k[BodyKinematics::wx] = spin.x;
    k[BodyKinematics::wy] = spin.y;
    k[BodyKinematics::wz] = spin.z;
    body.write(BodyKinematics::name, k, BodyKinematics::width);
    body.finish_window();
  }
}

TEST(BodyPrescribedMotion, MeshFollowsThePoseContinuityHoldsAndTheDragIsStokes) {
  const fs::path dir = copy_body_case("moving");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double vz = -0.01;

  // (a) The body's points follow the pose exactly; the walls stay.
  const auto reference = read_points(dir / "fluid/constant/polyMesh/points");
  const auto meshes = moved_meshes(dir / "fluid");
  ASSERT_GE(meshes.size(), 3u) << "moved meshes written every 0.1 s";
  const double tol = 1e-12;
  for (const auto& [t, folder] : meshes) {
    const auto points = read_points(folder / "polyMesh/points");
    ASSERT_EQ(points.size(), reference.size());
    double body_error = 0, wall_error = 0;
    std::size_t body_points = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec& X = reference[i];
      const Vec& x = points[i];
      if (X.x <= kHalfSide + tol && X.y <= kHalfSide + tol && std::abs(X.z - kCentreZ) <= kHalfSide + tol) {
        ++body_points;
        body_error = std::max({body_error, std::abs(x.x - X.x), std::abs(x.y - X.y), std::abs(x.z - (X.z + vz * t))});
      }
      if (X.z <= tol || X.z >= kBoxHeight - tol) wall_error = std::max(wall_error, std::abs(x.z - X.z));
      EXPECT_GE(x.z, 0.0);
    }
    EXPECT_EQ(body_points, 5u * 5 * 9 - 4 * 4 * 7) << "the quarter cube's surface points";
    std::printf("t = %g s: %zu body points, largest distance from the pose %.3e m\n", t, body_points, body_error);
    EXPECT_LT(body_error, 1e-9) << "t = " << t;
    EXPECT_EQ(wall_error, 0.0) << "t = " << t;
  }

  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const auto time = m.column("time"), z = m.column("body_z"), fz = m.column("body_Fz");
  ASSERT_EQ(time.size(), 60u);
  for (std::size_t i = 0; i < time.size(); ++i) EXPECT_NEAR(z[i], kCentreZ + vz * time[i], 1e-12) << i;

  // (b) Continuity on the moving mesh at the solver's tolerance.
  const double continuity = max_of(m.column("continuity_error"));
  std::printf("largest continuity error (OpenFOAM's sum local) %.3e\n", continuity);
  EXPECT_LT(continuity, 1e-9);
  EXPECT_LT(max_of(m.column("max_non_orthogonality")), 1e-3) << "the stretched mesh stays Cartesian";
  EXPECT_EQ(max_of(m.column("body_frozen")), 0.0);

  // (c) The whole cube's force: the mirror images cancel sideways; upwards,
  // buoyancy plus the drag of the downward motion.
  const double volume = std::pow(2 * kHalfSide, 3);
  const double buoyancy = kRho * kG * volume;
  const double drag = fz.back() - buoyancy;
  const double expected = confined_cube_drag(-vz);
  std::printf("drag %.6e N, expected (Stokes cube, confined) %.6e N: %+.1f%%\n", drag, expected,
              100 * (drag / expected - 1));
  // 10%: 4 cells per half side of the cube, and the estimate leaves out the end
  // walls 26 mm away (README.md).
  EXPECT_NEAR(drag, expected, 0.1 * expected);
  EXPECT_LT(std::abs(m.column("body_Fx").back()), 1e-12 * fz.back());
  EXPECT_LT(std::abs(m.column("body_Fy").back()), 1e-12 * fz.back());

  // What the body received is what the fluid computed, one window later.
  const auto got = read_csv(dir / "body_traction_received.csv");
  const auto got_fz = got.column("Fz");
  ASSERT_EQ(got_fz.size(), fz.size() - 1);
  EXPECT_NEAR(got_fz.back(), fz[fz.size() - 2], 1e-6 * std::abs(fz[fz.size() - 2]));
}

namespace {
// OpenFOAM's own pimpleFoam on the body-frame problem (a copy of the static
// case's fluid folder): the same mesh, schemes and solver settings, its forces
// function object on the quarter cube. No gravity: its p has no hydrostatic
// part, so its force is the drag alone. Returns the whole cube's drag at `end`.
double pimple_foam_drag(const fs::path& fluid, double end) {
  const std::string dir = fluid.string();
  std::ofstream(fluid / "constant/transportProperties")
      << "FoamFile { version 2.0; format ascii; class dictionary; object transportProperties; }\n"
      << "transportModel Newtonian;\nnu " << kNu << ";\n";
  std::ofstream(fluid / "constant/turbulenceProperties")
      << "FoamFile { version 2.0; format ascii; class dictionary; object turbulenceProperties; }\n"
      << "simulationType laminar;\n";
  edit(fluid / "system/fvSchemes", R"(div\(\(\(voidfraction\*nu\)\*dev2\(T\(grad\(U\)\)\)\)\))",
       "div((nuEff*dev2(T(grad(U)))))");
  edit(fluid / "system/controlDict", R"(application\s+pfcFluidFoam;)", "application pimpleFoam;");
  edit(fluid / "system/controlDict", R"(endTime\s+[0-9.eE+-]+;)", "endTime " + std::to_string(end) + ";");
  std::ofstream(fluid / "system/controlDict", std::ios::app)
      << "functions { drag { type forces; libs (\"libforces.so\"); writeControl timeStep; writeInterval 1;\n"
      << "  patches (body); rho rhoInf; rhoInf " << kRho << "; CofR (0 0 " << kCentreZ << "); } }\n";
  const std::string env = "WM_PROJECT_DIR=/usr/share/openfoam ";
  for (const std::string tool : {"blockMesh", "pimpleFoam"}) {
    const std::string cmd = env + tool + " -case " + dir + " > " + dir + "/log." + tool + " 2>&1";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error(tool + " failed: see " + dir + "/log." + tool);
  }
  // force.dat rows: time ((total) (pressure) (viscous)); the last row's total z.
  std::istringstream rows(read_file(fluid / "postProcessing/drag/0/force.dat"));
  std::string line, last;
  while (std::getline(rows, line))
    if (!line.empty() && line[0] != '#') last = line;
  std::vector<double> v;
  const std::regex number(R"([-+]?[0-9.]+(?:[eE][-+]?[0-9]+)?)");
  for (auto it = std::sregex_iterator(last.begin(), last.end(), number); it != std::sregex_iterator(); ++it)
    v.push_back(std::stod(it->str()));
  if (v.size() < 4 || std::abs(v[0] - end) > 1e-9)
    throw std::runtime_error("pimpleFoam's force.dat does not end at t = " + std::to_string(end) + ": '" + last + "'");
  return 4 * v[3];  // four mirror images of the quarter
}
}  // namespace

// In the body's frame the moving case is a cube at rest in a box whose walls
// move up at 10 mm/s, fluid entering at the floor and leaving at the top: on a
// static mesh the same drag (the end walls differ only by the 1 mm the floor
// comes closer in the lab frame). Measured 1e-5 apart; before the flux without
// particles was pimpleFoam's (pEqn.H), 1.2%. OpenFOAM's pimpleFoam on the
// body-frame problem gives the reference: measured 1.3e-4 from both, 5% before.
TEST(BodyPrescribedMotion, MovingMeshDragEqualsPimpleFoamsInTheBodysFrame) {
  const double end = 0.1;
  const fs::path moving = copy_body_case("frame-moving"), still = copy_body_case("frame-static");
  for (const auto& dir : {moving, still}) edit(dir / "case.yaml", R"(end: 0.3)", "end: 0.1");
  fs::remove(still / "fluid/constant/dynamicMeshDict");
  edit(still / "fluid/constant/couplingProperties", R"(freezeGap\s+[0-9.eE+-]+;)", "freezeGap 0.001;\n    fixed true;");
  edit(still / "case.yaml", R"(needs: \[body_kinematics\])", "needs: []");
  edit(still / "fluid/0/U", R"(walls\s+\{ type noSlip; \})", "walls { type fixedValue; value uniform (0 0 0.01); }");
  const fs::path pimple = still.string() + "-pimpleFoam";
  fs::remove_all(pimple);
  fs::copy(still / "fluid", pimple, fs::copy_options::recursive);
  const auto a = run_pfc(moving / "case.yaml");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run_pfc(still / "case.yaml");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const double buoyancy = kRho * kG * std::pow(2 * kHalfSide, 3);
  const double drag_moving =
      read_csv(moving / "fluid/postProcessing/pfc/monitors.csv").column("body_Fz").back() - buoyancy;
  const double drag_static =
      read_csv(still / "fluid/postProcessing/pfc/monitors.csv").column("body_Fz").back() - buoyancy;
  const double drag_pimple = pimple_foam_drag(pimple, end);
  std::printf(
      "drag at t = %g s: moving mesh %.6e N, static mesh in the body's frame %.6e N (%+.4f%%), "
      "pimpleFoam in the body's frame %.6e N (moving %+.4f%%)\n",
      end, drag_moving, drag_static, 100 * (drag_static / drag_moving - 1), drag_pimple,
      100 * (drag_moving / drag_pimple - 1));
  EXPECT_NEAR(drag_moving, drag_static, 1e-3 * drag_static);
  EXPECT_NEAR(drag_moving, drag_pimple, 3e-3 * drag_pimple);
  EXPECT_NEAR(drag_static, drag_pimple, 3e-3 * drag_pimple);
}

// A body at rest in a fluid at rest feels Archimedes' buoyancy, whole (four
// quarter images), and nothing sideways; it needs no kinematics.
TEST(BodyPrescribedMotion, FixedBodyFeelsArchimedesBuoyancy) {
  const fs::path dir = copy_body_case("fixed");
  edit(dir / "fluid/constant/couplingProperties", R"(freezeGap\s+[0-9.eE+-]+;)", "freezeGap 0.001;\n    fixed true;");
  edit(dir / "case.yaml", R"(needs: \[body_kinematics\])", "needs: []");
  edit(dir / "case.yaml", R"(end: 0.3)", "end: 0.05");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const double buoyancy = kRho * kG * std::pow(2 * kHalfSide, 3);
  // The pressure starts at 0 and relaxes to the hydrostatic one (0.3% left at
  // 0.05 s); a missing mirror image would be 25% off.
  EXPECT_NEAR(m.column("body_Fz").back(), buoyancy, 5e-3 * buoyancy);
  EXPECT_LT(std::abs(m.column("body_Fx").back()), 1e-9 * buoyancy);
  EXPECT_LT(std::abs(m.column("body_Tx").back()) + std::abs(m.column("body_Tz").back()), 1e-12);
  EXPECT_EQ(m.column("body_z").back(), kCentreZ);
}

// Driven at 0.1 m/s into the floor, the mesh stops following at freezeGap and
// holds its pose; the run goes on without a NaN. freezeGap 8 mm keeps the
// squeezed cells' viscous number nu dt / dz^2 below 5 (README.md, "Time step").
TEST(BodyPrescribedMotion, MeshHoldsItsPoseBelowTheFreezeGap) {
  const fs::path dir = copy_body_case("freeze");
  edit(dir / "case.yaml", R"(PFC_TEST_BODY_VELOCITY=0 0 -0.01)", "PFC_TEST_BODY_VELOCITY=0 0 -0.1");
  edit(dir / "fluid/constant/couplingProperties", R"(freezeGap\s+[0-9.eE+-]+;)", "freezeGap 0.008;");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const auto gap = m.column("body_gap"), frozen = m.column("body_frozen"), time = m.column("time");
  const double freeze_gap = 0.008, initial_gap = kCentreZ - kHalfSide;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double requested_gap = initial_gap - 0.1 * time[i];
    EXPECT_GE(gap[i], freeze_gap) << i;
    if (requested_gap >= freeze_gap) {
      EXPECT_NEAR(gap[i], requested_gap, 1e-12) << i;
    } else {
      EXPECT_EQ(frozen[i], 1.0) << i;
    }
  }
  EXPECT_EQ(frozen.back(), 1.0);
  EXPECT_TRUE(std::isfinite(m.column("body_Fz").back()));
  EXPECT_NE(read_file(dir / "run/logs/fluid.log").find("comes within freezeGap 0.008 m of the domain's z min face"),
            std::string::npos);
}

// Squeezed cells pass a limit of the case: the run stops naming it and the
// sync point.
TEST(BodyPrescribedMotion, MeshQualityLimitStopsTheRun) {
  const fs::path dir = copy_body_case("quality");
  edit(dir / "case.yaml", R"(PFC_TEST_BODY_VELOCITY=0 0 -0.01)", "PFC_TEST_BODY_VELOCITY=0 0 -0.1");
  edit(dir / "fluid/constant/couplingProperties", R"(minVolume 0;)", "minVolume 5e-11;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("smallest cell volume"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("is not above the limit minVolume 5e-11"), std::string::npos) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(at sync point [1-9][0-9]* \(t = )"))) << r.output;
}

namespace {
// The faces of patch `name` of a mesh folder (polyMesh/faces and boundary), as
// their centres (the mean of their points: the faces here are planar rectangles).
std::vector<Vec> patch_face_centres(const fs::path& poly, const std::vector<Vec>& points, const std::string& name) {
  const std::string boundary = read_file(poly / "boundary");
  std::smatch m;
  if (!std::regex_search(boundary, m, std::regex(name + R"(\s*\{[^}]*nFaces\s+(\d+);[^}]*startFace\s+(\d+);)")))
    throw std::runtime_error((poly / "boundary").string() + ": no patch " + name);
  const std::size_t n = std::stoul(m[1].str()), start = std::stoul(m[2].str());
  const std::string faces = read_file(poly / "faces");
  std::smatch h;
  if (!std::regex_search(faces, h, std::regex(R"(\n(\d+)\s*\n\()"))) throw std::runtime_error("no face list");
  std::istringstream in(faces.substr(static_cast<std::size_t>(h.position(0) + h.length(0))));
  std::vector<Vec> centres;
  for (std::size_t f = 0; f < start + n; ++f) {
    std::size_t k = 0;
    char c = 0;
    in >> k >> c;
    Vec sum;
    for (std::size_t i = 0; i < k; ++i) {
      std::size_t id = 0;
      in >> id;
      sum.x += points.at(id).x / k;
      sum.y += points.at(id).y / k;
      sum.z += points.at(id).z / k;
    }
    in >> c;
    if (!in) throw std::runtime_error("bad face " + std::to_string(f));
    if (f >= start) centres.push_back(sum);
  }
  return centres;
}
}  // namespace

// The body patch's velocity is the mesh's translation plus w x (x_face - x_centre).
TEST(BodyPrescribedMotion, BodyPatchVelocityIsTranslationPlusRotation) {
  const fs::path dir = copy_body_case("rotation");
  edit(dir / "case.yaml", R"(end: 0.3)", "end: 0.01");
  edit(dir / "case.yaml", R"("PFC_TEST_BODY_VELOCITY=0 0 -0.01")",
       R"("PFC_TEST_BODY_VELOCITY=0 0 -0.01", "PFC_TEST_BODY_OMEGA=0.5 -1 2")");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path last = dir / "fluid/0.01";
  const auto points = read_points(last / "polyMesh/points");
  const auto centres = patch_face_centres(dir / "fluid/constant/polyMesh", points, "body");
  const std::string u = read_file(last / "U");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(u, m, std::regex(R"(body\s*\{[^}]*value\s+nonuniform List<vector>\s*(\d+)\s*\()")))
      << u;
  ASSERT_EQ(std::stoul(m[1].str()), centres.size());
  std::istringstream in(u.substr(static_cast<std::size_t>(m.position(0) + m.length(0))));
  const Vec w{0.5, -1, 2}, c{0, 0, kCentreZ - 0.01 * 0.01};
  double error = 0;
  for (const Vec& x : centres) {
    char open = 0, close = 0;
    Vec value;
    in >> open >> value.x >> value.y >> value.z >> close;
    ASSERT_TRUE(in && open == '(' && close == ')');
    const Vec d{x.x - c.x, x.y - c.y, x.z - c.z};
    const Vec expected{w.y * d.z - w.z * d.y, w.z * d.x - w.x * d.z, -0.01 + w.x * d.y - w.y * d.x};
    error = std::max(
        {error, std::abs(value.x - expected.x), std::abs(value.y - expected.y), std::abs(value.z - expected.z)});
  }
  EXPECT_LT(error, 1e-9) << "largest difference from v + w x r [m/s]";
}

// Bad input: each a clear error before the first window.
TEST(BodyPrescribedMotion, BodyPatchMissingFromTheMeshIsNamedWithThePatchesThatExist) {
  const fs::path dir = copy_body_case("nopatch");
  edit(dir / "fluid/constant/couplingProperties", R"(patch\s+body;)", "patch sphere;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("couplingProperties: body { patch sphere; }: the mesh has no patch 'sphere'; its patches "
                          "are (body walls symmetryX symmetryY)"),
            std::string::npos)
      << r.output;
}

TEST(BodyPrescribedMotion, BodyOutsideTheMeshIsRefused) {
  const fs::path dir = copy_body_case("outside");
  edit(dir / "fluid/constant/couplingProperties", R"(centre\s+\(0 0 0.03\);)", "centre (0 0 0.07);");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("body { centre (0 0 0.07); } lies outside the mesh"), std::string::npos) << r.output;
}

TEST(BodyPrescribedMotion, CentreAwayFromTheBodyPatchIsRefused) {
  const fs::path dir = copy_body_case("offcentre");
  edit(dir / "fluid/constant/couplingProperties", R"(centre\s+\(0 0 0.03\);)", "centre (0 0 0.02);");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("the patch lies around (0 0 0.03)"), std::string::npos) << r.output;
}

TEST(BodyPrescribedMotion, MovingBodyWithoutDynamicMeshDictSaysWhatToAdd) {
  const fs::path dir = copy_body_case("nodynamic");
  fs::remove(dir / "fluid/constant/dynamicMeshDict");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("constant/dynamicMeshDict is absent: add constant/dynamicMeshDict with"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("motionSolver pfcBodyStretch;"), std::string::npos) << r.output;
}

TEST(BodyPrescribedMotion, DynamicMeshDictWithoutBodySaysWhatToAdd) {
  const fs::path dir = copy_body_case("nobody");
  edit(dir / "fluid/constant/couplingProperties", R"(body\s*\{[^}]*\})", "");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("selects the motion solver pfcBodyStretch, but"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("has no body dictionary; add body {"), std::string::npos) << r.output;
}

TEST(BodyPrescribedMotion, MotionAcrossASymmetryPlaneIsRefused) {
  const fs::path dir = copy_body_case("acrosssymmetry");
  edit(dir / "case.yaml", R"(PFC_TEST_BODY_VELOCITY=0 0 -0.01)", "PFC_TEST_BODY_VELOCITY=0.01 0 -0.01");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("body_kinematics at sync point 0 moves the body"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("so the mesh cannot follow"), std::string::npos) << r.output;
}

// pfcBodyStretchCoeffs { rigidMargin M; }: the points within M of the body's
// box (along the direction it moves) move rigidly with it; the points beyond
// move less, towards the walls; a margin that reaches a wall at start is an
// error naming the key.
TEST(BodyPrescribedMotion, RigidMarginMovesTheCellsAroundTheBodyRigidly) {
  const fs::path dir = copy_body_case("margin");
  const double margin = 0.004;
  std::ofstream(dir / "fluid/constant/dynamicMeshDict", std::ios::app)
      << "pfcBodyStretchCoeffs { rigidMargin " << margin << "; }\n";
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double vz = -0.01, tol = 1e-12;
  const auto reference = read_points(dir / "fluid/constant/polyMesh/points");
  const auto meshes = moved_meshes(dir / "fluid");
  ASSERT_GE(meshes.size(), 3u);
  for (const auto& [t, folder] : meshes) {
    const auto points = read_points(folder / "polyMesh/points");
    ASSERT_EQ(points.size(), reference.size());
    double rigid_error = 0;
    std::size_t rigid = 0, outside_moved_less = 0, outside = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double Z = reference[i].z, z = points[i].z;
      if (std::abs(Z - kCentreZ) <= kHalfSide + margin + tol) {
        ++rigid;
        rigid_error = std::max(rigid_error, std::abs(z - (Z + vz * t)));
      } else if (Z > tol && Z < kBoxHeight - tol) {
        ++outside;
        if (std::abs(z - Z) < std::abs(vz * t) - 1e-12) ++outside_moved_less;
      }
    }
    std::printf("t = %g s: %zu points move rigidly (largest error %.3e m), %zu of %zu others move less\n", t, rigid,
                rigid_error, outside_moved_less, outside);
    EXPECT_GT(rigid, 5u * 5 * 9) << "more than the body's own points";
    EXPECT_LT(rigid_error, 1e-9) << "t = " << t;
    EXPECT_EQ(outside_moved_less, outside) << "t = " << t;
  }
  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  EXPECT_LT(max_of(m.column("max_non_orthogonality")), 1e-3) << "the mesh stays Cartesian";

  expect_stretch_coeffs_refused("margin-too-wide", "rigidMargin 0.03;",
                                "rigidMargin 0.03 m around the body patch body reaches the domain's z m");
}

// pfcBodyStretchCoeffs { rigidMargin M; marginSqueezeGap s; }: once the rigid
// box would come within s of the floor, the margin squeezes with the cells
// below it (margin M G/(M + s), cells below G s/(M + s) for a body gap G), so
// the mesh follows the body below M + freezeGap, the old freeze point; the
// body's points still move rigidly. A squeeze gap larger than the rigid box's
// distance to a wall at start is an error naming the key.
TEST(BodyPrescribedMotion, SqueezedMarginLetsTheMeshFollowBelowMarginPlusFreezeGap) {
  const fs::path dir = copy_body_case("squeeze");
  const double margin = 0.006, squeeze = 0.006, freeze_gap = 0.0035, vz = -0.1;
  edit(dir / "case.yaml", R"(PFC_TEST_BODY_VELOCITY=0 0 -0.01)", "PFC_TEST_BODY_VELOCITY=0 0 -0.1");
  edit(dir / "fluid/constant/couplingProperties", R"(freezeGap\s+[0-9.eE+-]+;)", "freezeGap 0.0035;");
  std::ofstream(dir / "fluid/constant/dynamicMeshDict", std::ios::app)
      << "pfcBodyStretchCoeffs { rigidMargin " << margin << "; marginSqueezeGap " << squeeze << "; }\n";
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;

  // The mesh follows down to the body gap G at which G s/(M + s) = freezeGap
  // (7 mm), below M + freezeGap (9.5 mm), where it froze without the squeeze.
  const double initial_gap = kCentreZ - kHalfSide, follows_to = freeze_gap * (margin + squeeze) / squeeze;
  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const auto gap = m.column("body_gap"), frozen = m.column("body_frozen"), time = m.column("time");
  double lowest_followed = INFINITY;
  for (std::size_t i = 0; i < time.size(); ++i) {
    const double requested_gap = initial_gap + vz * time[i];
    if (requested_gap > follows_to + 1e-9) {
      EXPECT_NEAR(gap[i], requested_gap, 1e-12) << i;
      EXPECT_EQ(frozen[i], 0.0) << i;
      lowest_followed = std::min(lowest_followed, gap[i]);
    } else if (requested_gap < follows_to - 1e-9) {
      EXPECT_EQ(frozen[i], 1.0) << i;
    }
  }
  std::printf("the mesh followed the body down to a gap of %.4g mm (margin + freezeGap %.4g mm)\n",
              1e3 * lowest_followed, 1e3 * (margin + freeze_gap));
  const double window_step = -vz * 5e-3;  // the gap closes by 0.5 mm per window
  EXPECT_LE(lowest_followed, follows_to + window_step + 1e-9);
  EXPECT_LT(lowest_followed, margin + freeze_gap - 3 * window_step);
  EXPECT_TRUE(std::isfinite(m.column("body_Fz").back()));

  // At t = 0.2 s (gap 8 mm, margin squeezed to 4 mm): the body's points moved
  // by d, the margin's points linearly onto [G - M', G], those below onto
  // [0, G - M'].
  const auto reference = read_points(dir / "fluid/constant/polyMesh/points");
  const auto points = read_points(dir / "fluid/0.2/polyMesh/points");
  ASSERT_EQ(points.size(), reference.size());
  const double t = 0.2, G = initial_gap + vz * t, squeezed = margin * G / (margin + squeeze);
  const double body_low = kCentreZ - kHalfSide, edge = body_low - margin;
  double worst = 0;
  std::size_t in_margin = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double Z = reference[i].z;
    if (Z > kCentreZ + kHalfSide) continue;  // above: stretched, as without squeeze
    double expected;
    if (Z >= body_low) {
      expected = Z + vz * t;
    } else if (Z > edge) {
      expected = (G - squeezed) + (Z - edge) * squeezed / margin;
      ++in_margin;
    } else {
      expected = Z * (G - squeezed) / edge;
    }
    worst = std::max(worst, std::abs(points[i].z - expected));
  }
  std::printf("t = 0.2 s: %zu points in the squeezed margin; largest distance from the map %.3e m\n", in_margin, worst);
  EXPECT_GT(in_margin, 0u);
  EXPECT_LT(worst, 1e-12);

  expect_stretch_coeffs_refused("squeeze-too-wide", "rigidMargin 0.006; marginSqueezeGap 0.03;",
                                "marginSqueezeGap 0.03 m is more than the rigid box's distance");
}
