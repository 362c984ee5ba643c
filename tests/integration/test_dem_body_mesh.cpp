// The body as a moving wall mesh in pfc-liggghts (--body-mesh, docs/dem-adapter.md
// "The body as a moving wall"): real LIGGGHTS, the real coupler and the real
// pfc-rigidbody with a prescribed motion (muParser expressions of t).
//  - Drift: a box mesh on a prescribed path with rotation for 1e4 windows
//    follows the exact pose (the expressions evaluated here) to round-off.
//  - Force: particles resting on a plate held fixed, then moved up with a
//    constant acceleration a: the window-averaged contact force on the plate
//    is -m g, then -m (g + a).
//  - Hosted (--body-dynamics: pfc-liggghts integrates the body, sub-cycled
//    with the DEM): a heavy plate dropped on a layer of spheres on a floor
//    comes to rest carried by them (their force = its weight, Newton's first
//    law) and never rises above its release height (the contacts dissipate);
//    the mesh is where the body is.
//  - Bad input: each refused before the first window with one message.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string kBin = PFC_BIN_DIR;
constexpr double kPi = 3.14159265358979323846;

using Vec = std::array<double, 3>;

Vec add(const Vec& a, const Vec& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
Vec sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double norm(const Vec& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// Rodrigues: p turned by `angle` about the unit `axis`.
Vec rotated(const Vec& p, const Vec& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  const double d = axis[0] * p[0] + axis[1] * p[1] + axis[2] * p[2];
  const Vec x = {axis[1] * p[2] - axis[2] * p[1], axis[2] * p[0] - axis[0] * p[2], axis[0] * p[1] - axis[1] * p[0]};
  Vec out;
  for (int i = 0; i < 3; ++i) out[i] = p[i] * c + x[i] * s + axis[i] * d * (1 - c);
  return out;
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool built() { return fs::exists(kBin + "/pfc-liggghts") && fs::exists(kBin + "/pfc-rigidbody"); }

std::vector<fs::path>& folders() {
  static std::vector<fs::path> f;
  return f;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-dem-body-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  folders().push_back(dir);
  return dir;
}

// A closed box mesh (12 triangles, outward normals), ASCII STL.
void write_box_stl(const fs::path& file, const Vec& centre, const Vec& half) {
  std::ofstream out(file);
  out.precision(17);
  out << "solid box\n";
  const auto corner = [&](int i) {
    return Vec{centre[0] + ((i & 1) ? half[0] : -half[0]), centre[1] + ((i & 2) ? half[1] : -half[1]),
               centre[2] + ((i & 4) ? half[2] : -half[2])};
  };
  // Faces as corner indices, counter-clockwise seen from outside.
  const int faces[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : faces)
    for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, std::array<int, 3>{f[0], f[2], f[3]}}) {
      out << " facet normal 0 0 0\n  outer loop\n";
      for (int k : tri) {
        const Vec p = corner(k);
        out << "   vertex " << p[0] << " " << p[1] << " " << p[2] << "\n";
      }
      out << "  endloop\n endfacet\n";
    }
  out << "endsolid box\n";
}

// A LIGGGHTS script: box [0, L]^3 (walls: none), Hertz contacts, the body
// mesh `body` from body.stl with its reference point, and `extra` (particles).
std::string script(double dem_dt, int steps_per_window, const Vec& reference, const std::string& extra,
                   double box = 0.1, const std::string& mesh_style = "mesh/surface/stress", bool wall = true) {
  std::ostringstream s;
  s.precision(12);
  s << "atom_style granular\natom_modify map array sort 0 0\nboundary f f f\nnewton off\ncommunicate single vel yes\n"
    << "units si\nregion domain block 0 " << box << " 0 " << box << " 0 " << box << " units box\n"
    << "create_box 1 domain\nneighbor 0.0005 bin\nneigh_modify delay 0\n"
    << "fix m1 all property/global youngsModulus peratomtype 1.0e7\n"
    << "fix m2 all property/global poissonsRatio peratomtype 0.3\n"
    << "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3\n"
    << "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n"
    << "pair_style gran model hertz tangential history\npair_coeff * *\n"
    << "timestep " << dem_dt << "\n"
    << "fix body all " << mesh_style << " file body.stl type 1 reference_point " << reference[0] << " " << reference[1]
    << " " << reference[2] << "\n"
    << (wall ? "fix body_wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes body\n" : "")
    << "fix integr all nve/sphere\n"
    << extra << "fix cfd all couple/cfd couple_every " << steps_per_window << " mpi\n"
    << "fix cfd_force all couple/cfd/force\nthermo 100000\n";
  return s.str();
}

struct CaseSpec {
  std::string name;
  std::string script;
  std::string body;  // body.yaml
  double window = 1e-3, end = 0.01, dem_dt = 1e-5;
  bool contact_forces = false;
  std::string dem_args = "--body-mesh, body";
  bool hosted = false;  // one participant: pfc-liggghts with --body-dynamics body.yaml
};

fs::path write_case(const CaseSpec& c) {
  const fs::path dir = fresh_folder(c.name);
  std::ofstream(dir / "in.liggghts") << c.script;
  std::ofstream(dir / "body.yaml") << c.body;
  char numbers[256];
  std::snprintf(numbers, sizeof numbers, "time: {window: %.17g, end: %.17g}\n", c.window, c.end);
  // Hosted: pfc-liggghts integrates the body and is the only participant.
  std::ofstream out(dir / "case.yaml");
  out << "pfc_case: 1\nname: dem-body-" << c.name << "\n"
      << numbers << "transport: {type: zmq, timeout: 30, connect_timeout: 60}\n"
      << "scheme: {type: serial_staggered, order: [" << (c.hosted ? "" : "body, ") << "dem]}\n"
      << "participants:\n";
  if (!c.hosted)
    out << "  - {name: body, role: body, executable: " << kBin
        << "/pfc-rigidbody, args: [--input, body.yaml], dt: " << c.window << ", offers: [body_kinematics], needs: ["
        << (c.contact_forces ? "contact_forces" : "") << "]}\n";
  out << "  - {name: dem, role: dem, executable: " << kBin << "/pfc-liggghts, args: [--script, in.liggghts, "
      << c.dem_args << "], dt: " << c.dem_dt << ", offers: [particle_state"
      << (c.hosted           ? ", body_kinematics"
          : c.contact_forces ? ", contact_forces"
                             : "")
      << "], needs: [" << (c.hosted ? "" : "body_kinematics") << "]}\n";
  return dir;
}

struct RunResult {
  int exit_code = -1;
  std::string output;
};

RunResult run_pfc(const fs::path& dir) {
  const std::string cmd = "timeout 300 " + kBin + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                          (dir / "pfc.out").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(dir / "pfc.out")};
}

// The rows of a CSV file with a header, columns by name.
struct Csv {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << "no column " << name;
    return static_cast<std::size_t>(it - names.begin());
  }
};
Csv read_csv(const fs::path& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) csv.names.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(std::stod(c));
    csv.rows.push_back(row);
  }
  return csv;
}

class DemBodyMesh : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!built()) GTEST_SKIP() << "pfc-liggghts is not built (LIGGGHTS not found)";
  }
  void TearDown() override {
    for (const auto& dir : folders()) {
      std::error_code ec;
      if (!HasFailure())
        fs::remove_all(dir, ec);
      else
        std::printf("[ kept     ] %s\n", dir.c_str());
    }
    folders().clear();
  }
};

// ---------------------------------------------------------------------------
// Drift: the prescribed path, as the body's input states it and as evaluated here.
const Vec kAxis = {1.0 / 3, 2.0 / 3, 2.0 / 3};
Vec path_position(double t) {
  return {0.05 + 0.01 * std::sin(5 * t), 0.05 + 0.01 * (1 - std::cos(3 * t)), 0.05 + 0.02 * t};
}
double path_angle(double t) { return 2 * t + 3 * t * t * t * t; }

TEST_F(DemBodyMesh, MeshFollowsAPrescribedPathWithRotationFor1e4WindowsToRoundOff) {
  CaseSpec c;
  c.name = "drift";
  c.window = 1e-4;
  c.dem_dt = 2.5e-5;  // 4 DEM steps per window
  c.end = 1.0;        // 1e4 windows; the box turns by 5 rad about a tilted axis
  const Vec start = path_position(0);
  c.script = script(c.dem_dt, 4, start, "");
  c.body =
      "body: {shape: box, size: [0.01, 0.006, 0.004], density: 1000}\n"
      "constraint:\n  type: prescribed\n"
      "  position: [\"0.05 + 0.01*sin(5*t)\", \"0.05 + 0.01*(1 - cos(3*t))\", \"0.05 + 0.02*t\"]\n"
      "  angle: \"2*t + 3*t^4\"\n  axis: [0.3333333333333333, 0.6666666666666666, 0.6666666666666666]\n"
      "output: {trajectory: trajectory.csv}\n";
  const fs::path dir = write_case(c);
  write_box_stl(dir / "body.stl", start, {0.005, 0.003, 0.002});
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const Csv pose = read_csv(dir / "pfc-liggghts-body.csv");
  ASSERT_EQ(pose.rows.size(), 10001u) << "the start and one row per window";
  const auto& first = pose.rows.front();
  const Vec node0 = {first[pose.col("node_x")], first[pose.col("node_y")], first[pose.col("node_z")]};
  double drift_ref = 0, drift_node = 0, drift_angle = 0, last_ref = 0, last_node = 0;
  for (std::size_t k = 1; k < pose.rows.size(); ++k) {
    const auto& row = pose.rows[k];
    const double t = row[pose.col("t")];
    EXPECT_NEAR(t, k * c.window, 1e-9);
    const Vec x = path_position(t);
    const Vec ref = {row[pose.col("x")], row[pose.col("y")], row[pose.col("z")]};
    const Vec node = {row[pose.col("node_x")], row[pose.col("node_y")], row[pose.col("node_z")]};
    const Vec exact_node = add(x, rotated(sub(node0, start), kAxis, path_angle(t)));
    last_ref = norm(sub(ref, x));
    last_node = norm(sub(node, exact_node));
    drift_ref = std::max(drift_ref, last_ref);
    drift_node = std::max(drift_node, last_node);
    // Orientation the nodes give against the exact one: the angle of
    // r = conj(q_exact) q, 2 atan2(|r_vec|, |r_w|) (q and -q are one rotation).
    const double half = path_angle(t) / 2;
    const double e[4] = {std::cos(half), std::sin(half) * kAxis[0], std::sin(half) * kAxis[1],
                         std::sin(half) * kAxis[2]};
    const double q[4] = {row[pose.col("q0")], row[pose.col("q1")], row[pose.col("q2")], row[pose.col("q3")]};
    const double rw = e[0] * q[0] + e[1] * q[1] + e[2] * q[2] + e[3] * q[3];
    const Vec rv = {e[0] * q[1] - q[0] * e[1] - (e[2] * q[3] - e[3] * q[2]),
                    e[0] * q[2] - q[0] * e[2] - (e[3] * q[1] - e[1] * q[3]),
                    e[0] * q[3] - q[0] * e[3] - (e[1] * q[2] - e[2] * q[1])};
    drift_angle = std::max(drift_angle, 2 * std::atan2(norm(rv), std::abs(rw)));
  }
  std::printf(
      "[ drift    ] 1e4 windows, 5 rad: reference point vs exact path: largest %.3g m, at the end %.3g m; first node: "
      "largest %.3g m, at the end %.3g m; orientation from the nodes: largest %.3g rad\n",
      drift_ref, last_ref, drift_node, last_node, drift_angle);
  // Round-off: the coordinates are ~0.05 m (double: 7e-18 m per operation);
  // the mesh is moved from where it is each window, so nothing adds up.
  EXPECT_LT(drift_ref, 1e-13);
  EXPECT_LT(drift_node, 1e-13);
  EXPECT_LT(drift_angle, 1e-11);  // rad: 5e-14 m at the mesh's corners, 6 mm from its centre

  // The rigid-body service's own trajectory (12 digits) says the same pose.
  const Csv body = read_csv(dir / "trajectory.csv");
  ASSERT_EQ(body.rows.size(), pose.rows.size());
  const auto& b = body.rows.back();
  const auto& m = pose.rows.back();
  for (const char* col : {"x", "y", "z"}) EXPECT_NEAR(b[body.col(col)], m[pose.col(col)], 1e-11) << col;
  const double sign = b[body.col("q0")] * m[pose.col("q0")] < 0 ? -1 : 1;  // q and -q: one rotation
  for (const char* col : {"q0", "q1", "q2", "q3"}) EXPECT_NEAR(b[body.col(col)], sign * m[pose.col(col)], 1e-11) << col;
}

// ---------------------------------------------------------------------------
// Force: 16 spheres (d 2 mm, 2500 kg/m3) in one layer on a plate, settled in
// the script; the plate holds still for 30 windows, then accelerates upward at
// a = 5 m/s2 (z = z0 + a/2 (t - 0.03)^2). The layer's centre lies kOffset in x
// from the plate's centre of mass: each sphere presses equally, so the torque
// about the centre of mass is Ty = kOffset |Fz|.
constexpr double kRadius = 0.001, kDensity = 2500, kG = 9.81, kA = 5.0, kT1 = 0.03, kOffset = 0.0015;

std::string resting_particles(double top, int settle_steps) {
  std::ostringstream s;
  s.precision(17);
  s << "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n";
  int n = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      s << "create_atoms 1 single " << 0.0455 + kOffset + 0.003 * i << " " << 0.0455 + 0.003 * j << " "
        << top + kRadius + 2e-5 << " units box\n";
      ++n;
    }
  s << "set group all diameter " << 2 * kRadius << " density " << kDensity << "\n";
  s << "run " << settle_steps << "\n";  // 50 ms: they land and come to rest
  return s.str();
}

// `settle_steps`: the DEM steps the script runs before coupling. A multiple of
// the 100 steps per window lets LIGGGHTS' fix ave/time average each window;
// otherwise pfc-liggghts runs one step at a time and sums them.
void expect_window_averaged_force(const std::string& name, int settle_steps) {
  CaseSpec c;
  c.name = name;
  c.window = 1e-3;
  c.dem_dt = 1e-5;  // 100 DEM steps per window
  c.end = 0.08;     // 30 windows at rest, 50 accelerating (6.25 mm up)
  c.contact_forces = true;
  const Vec centre = {0.05, 0.05, 0.02};
  c.script = script(c.dem_dt, 100, centre, resting_particles(centre[2] + 0.002, settle_steps));
  c.body =
      "body: {shape: box, size: [0.02, 0.02, 0.004], density: 1000}\n"
      "constraint:\n  type: prescribed\n"
      "  position: [\"0.05\", \"0.05\", \"t > 0.03 ? 0.02 + 2.5*(t - 0.03)^2 : 0.02\"]\n"
      "output: {trajectory: trajectory.csv}\n";
  const fs::path dir = write_case(c);
  write_box_stl(dir / "body.stl", centre, {0.01, 0.01, 0.002});
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;

  const double m = 16 * kDensity * 4.0 / 3.0 * kPi * kRadius * kRadius * kRadius;
  const Csv pose = read_csv(dir / "pfc-liggghts-body.csv");
  ASSERT_EQ(pose.rows.size(), 81u);
  double worst_rest = 0, worst_moving = 0;
  for (std::size_t k = 1; k < pose.rows.size(); ++k) {
    const auto& row = pose.rows[k];
    const double t_end = row[pose.col("t")];
    const double fz = row[pose.col("Fz")];
    // The particles press on the plate: the force on it points down.
    if (t_end > 0.005 && t_end <= kT1 + 1e-9) worst_rest = std::max(worst_rest, std::abs(fz / (-m * kG) - 1));
    // After the start of the acceleration, 10 windows for the layer to follow.
    if (t_end > kT1 + 0.01) worst_moving = std::max(worst_moving, std::abs(fz / (-m * (kG + kA)) - 1));
    EXPECT_NEAR(row[pose.col("Fx")], 0, 1e-6 * m * kG);
    EXPECT_NEAR(row[pose.col("Fy")], 0, 1e-6 * m * kG);
    if (t_end > 0.005) {
      EXPECT_NEAR(row[pose.col("Ty")], -kOffset * fz, 1e-3 * kOffset * m * kG) << "window ending at " << t_end;
      EXPECT_NEAR(row[pose.col("Tx")], 0, 1e-6 * kOffset * m * kG);
      EXPECT_NEAR(row[pose.col("Tz")], 0, 1e-6 * kOffset * m * kG);
    }
  }
  std::printf(
      "[ force    ] %s: m g = %.6g N: largest error of the window mean at rest %.3g%%, accelerating at %g m/s2 %.3g%% "
      "(of m (g + a) = %.6g N)\n",
      name.c_str(), m * kG, 100 * worst_rest, kA, 100 * worst_moving, m * (kG + kA));
  EXPECT_LT(worst_rest, 1e-3);
  EXPECT_LT(worst_moving, 2e-3);

  // What pfc-rigidbody used in window k is what the DEM sent in window k - 1.
  const Csv body = read_csv(dir / "trajectory.csv");
  ASSERT_EQ(body.rows.size(), pose.rows.size());
  for (std::size_t k = 2; k < body.rows.size(); ++k)
    EXPECT_NEAR(body.rows[k][body.col("dem_fz")], pose.rows[k - 1][pose.col("Fz")], 1e-11 * m * kG) << k;
}

TEST_F(DemBodyMesh, WindowAveragedContactForceIsTheWeightThenMassTimesGPlusA) {
  expect_window_averaged_force("force", 5000);
}

TEST_F(DemBodyMesh, WindowAveragedContactForceSummedStepByStepWhenWindowsAreNotAligned) {
  expect_window_averaged_force("force-steps", 5050);
}

// ---------------------------------------------------------------------------
// Bad input, each one message before the first window.
CaseSpec bad_case(const std::string& name) {
  CaseSpec c;
  c.name = name;
  c.window = 1e-3;
  c.dem_dt = 1e-5;
  c.end = 0.003;
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05}, "");
  c.body =
      "body: {shape: box, size: [0.01, 0.01, 0.01], density: 1000}\n"
      "constraint: {type: prescribed, position: [\"0.05\", \"0.05\", \"0.05\"]}\n";
  return c;
}

RunResult run_bad(const CaseSpec& c) {
  const fs::path dir = write_case(c);
  write_box_stl(dir / "body.stl", {0.05, 0.05, 0.05}, {0.005, 0.005, 0.005});
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("participant 'dem' reported an error"), std::string::npos) << r.output;
  return r;
}

void expect_in(const std::string& output, const std::string& text) {
  EXPECT_NE(output.find(text), std::string::npos) << "'" << text << "' is not in:\n" << output;
}

TEST_F(DemBodyMesh, ScriptWithoutTheNamedMeshIsRefused) {
  auto c = bad_case("no-fix");
  c.dem_args = "--body-mesh, tube";
  const auto r = run_bad(c);
  expect_in(r.output, "the LIGGGHTS script in.liggghts has no fix `tube`, the body's wall mesh that --body-mesh tube");
  expect_in(r.output, "its mesh fixes are body");
  expect_in(r.output, "add `fix tube all mesh/surface/stress file body.stl type 1 reference_point X Y Z`");
}

TEST_F(DemBodyMesh, MeshWithoutStressIsRefused) {
  auto c = bad_case("no-stress");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05}, "", 0.1, "mesh/surface");
  const auto r = run_bad(c);
  expect_in(r.output,
            "`fix body all mesh/surface file body.stl type 1 reference_point 0.05 0.05 0.05` is a "
            "mesh/surface fix, but the body's wall mesh (--body-mesh body) must be a mesh/surface/stress");
}

TEST_F(DemBodyMesh, MeshThatNoWallGranUsesIsRefused) {
  auto c = bad_case("no-wall");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05}, "", 0.1, "mesh/surface/stress", false);
  const auto r = run_bad(c);
  expect_in(r.output, "has no `fix ... wall/gran` with the mesh `body`");
}

TEST_F(DemBodyMesh, ReferencePointAwayFromTheBodysCentreOfMassIsRefused) {
  auto c = bad_case("reference");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.052}, "");
  const auto r = run_bad(c);
  expect_in(r.output,
            "has its reference point at 0.05 0.05 0.052 m, but the body's centre of mass at the start is "
            "0.05 0.05 0.05 m");
  expect_in(r.output, "set `reference_point 0.05 0.05 0.05` in that line");
}

TEST_F(DemBodyMesh, ParticlesInsideTheBodyAreRefusedWithCountAndFirstTag) {
  auto c = bad_case("inside");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05},
                    "create_atoms 1 single 0.02 0.02 0.02 units box\n"
                    "create_atoms 1 single 0.051 0.05 0.05 units box\n"
                    "create_atoms 1 single 0.049 0.052 0.047 units box\n"
                    "set group all diameter 0.001 density 2500\n");
  const auto r = run_bad(c);
  expect_in(r.output, "2 of 3 particles have their centres inside the body mesh `body` (in.liggghts:");
  expect_in(r.output, "the first tag 2 at x, y, z = 0.051, 0.05, 0.05 m");
  expect_in(r.output, "Insert the particles outside the body in in.liggghts");
}

TEST_F(DemBodyMesh, MeshBeyondTheBoxIsRefused) {
  auto c = bad_case("box");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05}, "", 0.053);
  const auto r = run_bad(c);
  // LIGGGHTS itself stops while reading the mesh; pfc-liggghts adds the remedy.
  expect_in(r.output, "ERROR: Mesh (id body): 6 mesh elements have been lost");
  expect_in(r.output,
            "the body mesh `body` (in.liggghts:18, file body.stl) reached a face of the simulation box or "
            "beyond it, where LIGGGHTS loses mesh elements: make the box larger");
}

TEST_F(DemBodyMesh, MeshOnABoxFaceIsRefused) {
  auto c = bad_case("face");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05}, "", 0.055);
  const auto r = run_bad(c);
  expect_in(r.output, "spans x = 0.045 to 0.055 m, on a face of the simulation box (0 to 0.055 m)");
}

TEST_F(DemBodyMesh, MeshThatTheScriptMovesItselfIsRefused) {
  auto c = bad_case("own-mover");
  c.script = script(c.dem_dt, 100, {0.05, 0.05, 0.05}, "fix own all move/mesh mesh body linear 0 0 0.01\n");
  const auto r = run_bad(c);
  expect_in(r.output,
            "in.liggghts:21 (`fix own all move/mesh mesh body linear 0 0 0.01`): the script moves the body "
            "mesh `body` itself, but participant 'dem' needs body_kinematics");
}

// ---------------------------------------------------------------------------
// Hosted: a plate of 20 x 20 x 4 mm, 20 times heavier than the 16 spheres of
// 1 mm under it, which rest on a floor 10 mm above the box's bottom; the plate
// starts 2 mm above them and may only move along z (constraint line).
constexpr double kFloor = 0.01, kPlateDensity = 2000, kPlateHalf = 0.002, kDrop = 0.002;

// `settle_steps`: odd, the chunks do not start at multiples of their 2 steps, and
// pfc-liggghts sums the force step by step instead of LIGGGHTS' fix ave/time.
std::string layer_on_floor(int settle_steps) {
  std::ostringstream s;
  s.precision(17);
  s << "fix floor all wall/gran model hertz tangential history primitive type 1 zplane " << kFloor << "\n"
    << "fix gravi all gravity 9.81 vector 0.0 0.0 -1.0\n";
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      s << "create_atoms 1 single " << 0.0455 + 0.003 * i << " " << 0.0455 + 0.003 * j << " " << kFloor + kRadius + 2e-5
        << " units box\n";
  s << "set group all diameter " << 2 * kRadius << " density " << kDensity << "\nrun " << settle_steps << "\n";
  return s.str();
}

struct PlateRun {
  RunResult run;
  Csv pose, trajectory;
};

PlateRun drop_plate(const std::string& name, int settle_steps) {
  CaseSpec c;
  c.name = name;
  c.hosted = true;
  c.window = 1e-3;
  c.dem_dt = 1e-5;  // 100 DEM steps per window
  c.end = 0.5;      // the bounces die out by 0.4 s (the spheres' light mass damps the contacts)
  const Vec centre = {0.05, 0.05, kFloor + 2 * kRadius + kDrop + kPlateHalf};
  c.dem_args = "--body-mesh, body, --body-dynamics, body.yaml";
  c.script = script(c.dem_dt, 100, centre, layer_on_floor(settle_steps));
  std::ostringstream body;
  body.precision(17);
  body << "body: {shape: box, size: [0.02, 0.02, " << 2 * kPlateHalf << "], density: " << kPlateDensity
       << ", position: [" << centre[0] << ", " << centre[1] << ", " << centre[2] << "]}\n"
       << "gravity: [0, 0, -9.81]\nconstraint: {type: line, direction: [0, 0, 1]}\n"
       << "output: {trajectory: trajectory.csv}\n";
  c.body = body.str();
  const fs::path dir = write_case(c);
  write_box_stl(dir / "body.stl", centre, {0.01, 0.01, kPlateHalf});
  PlateRun r;
  r.run = run_pfc(dir);
  if (r.run.exit_code == 0) {
    r.pose = read_csv(dir / "pfc-liggghts-body.csv");
    r.trajectory = read_csv(dir / "trajectory.csv");
  }
  return r;
}

void expect_plate_at_rest_below_its_release(const std::string& name, int settle_steps) {
  const PlateRun r = drop_plate(name, settle_steps);
  ASSERT_EQ(r.run.exit_code, 0) << r.run.output;
  const double m = kPlateDensity * 0.02 * 0.02 * 2 * kPlateHalf;
  const Csv& tr = r.trajectory;
  const Csv& pose = r.pose;
  ASSERT_EQ(tr.rows.size(), 501u);
  ASSERT_EQ(pose.rows.size(), tr.rows.size());
  const double z0 = tr.rows[0][tr.col("z")];
  double highest_after_contact = -1, mesh_offset = 0, peak = 0, rest_error = 0;
  bool touched = false;
  for (std::size_t k = 1; k < tr.rows.size(); ++k) {
    const auto& row = tr.rows[k];
    const double fz = row[tr.col("dem_fz")];
    touched = touched || fz > 0;
    if (touched) highest_after_contact = std::max(highest_after_contact, row[tr.col("z")]);
    peak = std::max(peak, fz);
    for (const char* a : {"x", "y", "z"})
      mesh_offset = std::max(mesh_offset, std::abs(pose.rows[k][pose.col(a)] - row[tr.col(a)]));
    // The last 100 ms: at rest on the layer; the particles carry the weight.
    if (row[tr.col("t")] > 0.4 + 1e-9) {
      rest_error = std::max(rest_error, std::abs(pose.rows[k][pose.col("Fz")] / (m * kG) - 1));
      EXPECT_LT(std::abs(row[tr.col("vz")]), 1e-4) << "t = " << row[tr.col("t")];
    }
  }
  std::printf(
      "[ hosted   ] %s: plate m g = %.4g N dropped %g mm: highest point after the first contact %+.3g mm from its "
      "release "
      "(0 allowed), peak contact force %.1f m g; at rest the particles' force is m g within %.3g%%; mesh to body "
      "%.2g m\n",
      name.c_str(), m * kG, 1e3 * kDrop, 1e3 * (highest_after_contact - z0), peak / (m * kG), 100 * rest_error,
      mesh_offset);
  EXPECT_TRUE(touched);
  EXPECT_LE(highest_after_contact, z0);
  EXPECT_LT(rest_error, 5e-3);
  EXPECT_LT(mesh_offset, 1e-12);
}

TEST_F(DemBodyMesh, HostedPlateComesToRestOnTheParticlesAndNeverRisesAboveItsRelease) {
  expect_plate_at_rest_below_its_release("hosted-plate", 3000);  // 30 ms: the spheres at rest
}

TEST_F(DemBodyMesh, HostedPlateWithTheForceSummedStepByStep) {
  expect_plate_at_rest_below_its_release("hosted-plate-steps", 3001);
}

TEST_F(DemBodyMesh, HostedBodyWhereTheMeshIsNotIsRefused) {
  auto c = bad_case("hosted-elsewhere");
  c.hosted = true;
  c.dem_args = "--body-mesh, body, --body-dynamics, body.yaml";
  c.body = "body: {shape: box, size: [0.01, 0.01, 0.01], density: 1000, position: [0.05, 0.05, 0.06]}\n";
  const auto r = run_bad(c);
  expect_in(r.output, "the body's centre of mass at the start (its input file, --body-dynamics) is 0.05 0.05 0.06 m");
  expect_in(r.output, "set `reference_point 0.05 0.05 0.06` in that line");
}

TEST_F(DemBodyMesh, HostedChunkThatDoesNotDivideTheWindowIsRefused) {
  auto c = bad_case("hosted-chunk");
  c.hosted = true;
  c.dem_args = "--body-mesh, body, --body-dynamics, body.yaml, --body-chunk-steps, 30";
  c.body = "body: {shape: box, size: [0.01, 0.01, 0.01], density: 1000, position: [0.05, 0.05, 0.05]}\n";
  const auto r = run_bad(c);
  expect_in(r.output, "--body-chunk-steps 30 does not divide the window's 100 DEM steps");
}

TEST_F(DemBodyMesh, OfferingBodyKinematicsWithoutBodyDynamicsIsRefused) {
  auto c = bad_case("hosted-no-dynamics");
  c.hosted = true;
  const auto r = run_bad(c);
  expect_in(r.output,
            "participant 'dem' offers body_kinematics, which pfc-liggghts does only when it integrates the "
            "body: add `--body-dynamics BODY.yaml`");
}

TEST_F(DemBodyMesh, BodyDynamicsWithoutOfferingBodyKinematicsIsRefused) {
  auto c = bad_case("dynamics-not-offered");  // pfc-rigidbody is the body's participant
  c.dem_args = "--body-mesh, body, --body-dynamics, body.yaml";
  const auto r = run_bad(c);
  expect_in(r.output,
            "participant 'dem' has --body-dynamics body.yaml (pfc-liggghts integrates the body) but does "
            "not offer body_kinematics");
}

TEST_F(DemBodyMesh, BodyDynamicsWithoutABodyMeshIsRefused) {
  auto c = bad_case("dynamics-no-mesh");
  c.hosted = true;
  c.dem_args = "--body-dynamics, body.yaml";
  const auto r = run_bad(c);
  expect_in(r.output, "participant 'dem' has --body-dynamics body.yaml but no --body-mesh NAME");
}

TEST_F(DemBodyMesh, BodyKinematicsWithoutABodyMeshIsRefused) {
  auto c = bad_case("no-option");
  c.dem_args = "--lost-particles, stop";
  const auto r = run_bad(c);
  expect_in(r.output,
            "participant 'dem' needs body_kinematics, but pfc-liggghts has no body mesh: add `--body-mesh "
            "NAME` to its args");
}

}  // namespace
