// pfcFluidFoam's model A around a resolved body (issue 11, docs/fluid-adapter.md):
//  - the face weights of the pressure equation: with particles coupled but none
//    near the body, the body's drag is the linear scheme's (the drag of the run
//    without particles, and Stokes' within the case's 10%);
//  - particles on the moving mesh: a particle at a fixed world position lands in
//    the cell that holds it on the moved mesh (a new tag every window, so that
//    OpenFOAM's cell octree, not the previous window's cell, finds it); a centre
//    inside the body within its radius of the surface goes to the cell next to it,
//    a centre deeper inside or beyond the mesh is outside and counted;
//  - the gaussian void fraction next to the body (cases/body_in_bed: LIGGGHTS packs
//    2400 spheres around the cube, whose boundary-layer cells are a third of a
//    diameter): no cell above solidFractionMax, the particle volume conserved;
//  - body { wallMesh }: the DEM's STL must match the body patch.
// The body and the particles of the first two are played by this test binary
// (BodyInBedParticles.DISABLED_SendsProbeParticles, with PrescribedBody of
// test_body_prescribed_motion.cpp), through the real coupler and pfc_client.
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
using pfc::protocol::fields::ParticleForces;
using pfc::protocol::fields::ParticleState;
using pfc::test::edit;
using pfc::test::read_csv;
using pfc::test::read_file;
using pfc::test::run_pfc;

namespace {

constexpr double kPi = 3.14159265358979323846;
// cases/body_prescribed_motion: the cube of half side 2 mm at (0, 0, 30) mm,
// moving down at 10 mm/s; rho 1000, nu 1e-3, g 9.81.
constexpr double kHalfSide = 0.002, kCentreZ = 0.03, kVz = -0.01;
constexpr double kRho = 1000, kG = 9.81, kBoxHalfWidth = 0.02;
// The probe particles' radius and the density that keeps the explicit drag of the
// viscous fluid stable over a 5 ms window.
constexpr double kR = 0.0005, kDensity = 1e6;

struct P {
  double x, y, z;
};
// Fixed world positions in the cells that stretch below and above the cube.
constexpr P kBelow{0.006, 0.006, 0.015}, kAbove{0.010, 0.004, 0.045};

double volume(double r) { return 4.0 / 3.0 * kPi * r * r * r; }

// The numbers of an OpenFOAM ascii list file ("N\n(...)"), as text tokens with
// the parentheses of faces removed: labels, scalars or vectors.
std::vector<double> read_numbers(const fs::path& file, const std::string& after = "") {
  const std::string text = read_file(file);
  std::size_t start = 0;
  if (!after.empty()) {
    start = text.find(after);
    if (start == std::string::npos) throw std::runtime_error(file.string() + ": no " + after);
  }
  std::smatch m;
  const std::string rest = text.substr(start);
  if (!std::regex_search(rest, m, std::regex(R"(\n(\d+)\s*\n\()")))
    throw std::runtime_error(file.string() + ": no list");
  std::string body = rest.substr(static_cast<std::size_t>(m.position(0) + m.length(0)));
  for (char& c : body)
    if (c == '(' || c == ')') c = ' ';
  std::istringstream in(body);
  std::vector<double> v;
  for (double x; in >> x;) v.push_back(x);
  return v;
}

// Axis-aligned boxes of the cells of a hexahedral mesh (the stretched blockMesh
// stays Cartesian), from the points of `points_file` and the topology of `poly`.
struct CellBox {
  P lo{1e9, 1e9, 1e9}, hi{-1e9, -1e9, -1e9};
  bool holds(const P& p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  double volume() const { return (hi.x - lo.x) * (hi.y - lo.y) * (hi.z - lo.z); }
};

std::vector<CellBox> cell_boxes(const fs::path& poly, const fs::path& points_file) {
  const auto pts = read_numbers(points_file);
  const auto owner = read_numbers(poly / "owner");
  const auto neighbour = read_numbers(poly / "neighbour");
  // faces: "4(a b c d)" flattened to 4 a b c d
  const auto faces = read_numbers(poly / "faces");
  std::size_t n_cells = 0;
  for (double o : owner) n_cells = std::max(n_cells, static_cast<std::size_t>(o) + 1);
  std::vector<CellBox> boxes(n_cells);
  auto grow = [&](std::size_t c, std::size_t p) {
    CellBox& b = boxes[c];
    const double x = pts[3 * p], y = pts[3 * p + 1], z = pts[3 * p + 2];
    b.lo = {std::min(b.lo.x, x), std::min(b.lo.y, y), std::min(b.lo.z, z)};
    b.hi = {std::max(b.hi.x, x), std::max(b.hi.y, y), std::max(b.hi.z, z)};
  };
  std::size_t k = 0;
  for (std::size_t f = 0; f < owner.size(); ++f) {
    const auto n = static_cast<std::size_t>(faces.at(k++));
    for (std::size_t i = 0; i < n; ++i) {
      const auto p = static_cast<std::size_t>(faces.at(k++));
      grow(static_cast<std::size_t>(owner[f]), p);
      if (f < neighbour.size()) grow(static_cast<std::size_t>(neighbour[f]), p);
    }
  }
  return boxes;
}

long cell_holding(const std::vector<CellBox>& boxes, const P& p) {
  for (std::size_t c = 0; c < boxes.size(); ++c)
    if (boxes[c].holds(p)) return static_cast<long>(c);
  return -1;
}

std::vector<double> internal_field(const fs::path& file) { return read_numbers(file, "internalField"); }

// The name of OpenFOAM's time folder of t (timeFormat general).
std::string fmt_time(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

// cases/body_prescribed_motion with particles coupled: the DEM is this test binary
// sending `mode`'s particles every window.
fs::path body_case_with_particles(const std::string& tag, const std::string& mode, const std::string& end) {
  const fs::path dir = pfc::test::copy_case("body_prescribed_motion", tag);
  edit(dir / "case.yaml", R"(end: 0.3)", "end: " + end);
  edit(dir / "case.yaml", R"(order: \[body, fluid\])", "order: [body, dem, fluid]");
  edit(dir / "case.yaml", R"(offers: \[body_traction\])", "offers: [body_traction, particle_forces]");
  edit(dir / "case.yaml", R"(needs: \[body_kinematics\])", "needs: [body_kinematics, particle_state]");
  std::ofstream(dir / "case.yaml", std::ios::app)
      << "  - name: dem\n    role: dem\n    executable: ${pfc_bin}/pfc_solver_tests\n"
      << "    args: [--gtest_also_run_disabled_tests, --gtest_filter=BodyInBedParticles.DISABLED_SendsProbeParticles]\n"
      << "    env: [\"PFC_TEST_PARTICLES=" << mode << "\"]\n"
      << "    dt: 5.0e-3\n    offers: [particle_state]\n    needs: [particle_forces]\n";
  edit(dir / "fluid/constant/couplingProperties", R"(body\s*\{)",
       "particles true;\nvoidFractionModel centre;\ndragLaw stokes;\nbody\n{");
  return dir;
}

double last_drag(const fs::path& dir) {
  const double fz = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv").column("body_Fz").back();
  return fz - kRho * kG * std::pow(2 * kHalfSide, 3);
}

// Stokes drag of the cube in the box (test_body_prescribed_motion.cpp, README.md):
// 3 pi mu U d_n K (K = 1.08, Hinds) times Haberman & Sayre's wall factor.
double confined_cube_drag(double U) {
  const double d_n = std::cbrt(6 * std::pow(2 * kHalfSide, 3) / kPi);
  const double l = d_n / 2 / kBoxHalfWidth;
  const double wall = (1 - 0.75857 * std::pow(l, 5)) /
                      (1 - 2.1050 * l + 2.0865 * std::pow(l, 3) - 1.7068 * std::pow(l, 5) + 0.72603 * std::pow(l, 6));
  return 3 * kPi * kRho * 1e-3 * U * d_n * 1.08 * wall;
}

}  // namespace

// The DEM of these tests: in window k it sends the particles at the window's end
// (order [body, dem, fluid]). PFC_TEST_PARTICLES=far: three particles far from the
// cube; probe: a new tag every window at kBelow, tag 1 at kAbove, tag 2 inside
// the cube 0.2 mm from its x face (within its radius), tag 3 inside it 1.5 mm from
// every face, tag 4 1.5 mm above the mesh. The cube moves as PrescribedBody's.
TEST(BodyInBedParticles, DISABLED_SendsProbeParticles) {
  const char* mode_env = std::getenv("PFC_TEST_PARTICLES");
  ASSERT_NE(mode_env, nullptr);
  const std::string mode = mode_env;
  pfc::client::Participant dem("dem", {ParticleState::name}, {ParticleForces::name});
  pfc::client::Window w;
  while (dem.next_window(w)) {
    for (int s = 0; s < w.substeps; ++s) dem.heartbeat();
    const double t = w.time + w.length;
    const double zc = kCentreZ + kVz * t;
    std::vector<std::pair<double, P>> ps;
    if (mode == "far") {
      ps = {{1, {0.015, 0.015, 0.005}}, {2, {0.015, 0.015, 0.055}}, {3, {0.017, 0.005, 0.01}}};
    } else {
      ps = {{1000.0 + static_cast<double>(w.index), kBelow},
            {1, kAbove},
            {2, {kHalfSide - 0.0002, 0.001, zc}},
            {3, {0.0005, 0.0005, zc}},
            {4, {0.01, 0.01, 0.0615}}};
    }
    std::vector<double> rows(ps.size() * ParticleState::width, 0.0);
    for (std::size_t i = 0; i < ps.size(); ++i) {
      double* row = rows.data() + i * ParticleState::width;
      row[ParticleState::tag] = ps[i].first;
      row[ParticleState::x] = ps[i].second.x;
      row[ParticleState::y] = ps[i].second.y;
      row[ParticleState::z] = ps[i].second.z;
      row[ParticleState::radius] = kR;
      row[ParticleState::density] = kDensity;
    }
    dem.write(ParticleState::name, pfc::protocol::ElementType::f64, {ps.size(), ParticleState::width}, rows.data());
    dem.finish_window();
  }
}

// Item 1: particles coupled, none near the body: the face values and the flux
// without the pressure are pimpleFoam's wherever the drag carries no share of
// the resistance, so the cube's drag is that of the run without particles
// (which is pimpleFoam's scheme) to 0.1%; the series face pressure everywhere
// nearly doubled it (cases/body_prescribed_motion/README.md).
TEST(BodyInBed, ParticlesAwayFromTheBodyLeaveItsDragToTheLinearScheme) {
  const fs::path alone = pfc::test::copy_case("body_prescribed_motion", "linear-alone");
  edit(alone / "case.yaml", R"(end: 0.3)", "end: 0.1");
  const fs::path coupled = body_case_with_particles("linear-coupled", "far", "0.1");
  const auto a = run_pfc(alone / "case.yaml");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  const auto b = run_pfc(coupled / "case.yaml");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  const double drag_alone = last_drag(alone), drag_coupled = last_drag(coupled);
  const double stokes = confined_cube_drag(-kVz);
  std::printf("cube drag without particles %.6e N, with particles coupled %.6e N (%+.3f%%), confined Stokes %.6e N\n",
              drag_alone, drag_coupled, 100 * (drag_coupled / drag_alone - 1), stokes);
  const auto m = read_csv(coupled / "fluid/postProcessing/pfc/monitors.csv");
  EXPECT_EQ(m.column("particles").back(), 3.0);
  EXPECT_LT(m.column("max_solid_fraction").back(), 0.1) << "the particles were coupled";
  EXPECT_NEAR(drag_coupled, drag_alone, 1e-3 * drag_alone);
  EXPECT_NEAR(drag_coupled, stokes, 0.1 * stokes);
}

// Item 2: particles located on the moving mesh, and the treatment of centres in
// no cell.
TEST(BodyInBed, ParticlesAreLocatedOnTheMovedMeshAndCentresInTheBodyAreTreated) {
  const fs::path dir = body_case_with_particles("locate", "probe", "0.3");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path poly = dir / "fluid/constant/polyMesh";
  const double vp = volume(kR);
  long below_first = -1, below_last = -1;
  for (const double t : {0.1, 0.2, 0.3}) {
    const fs::path folder = dir / "fluid" / fmt_time(t);
    ASSERT_TRUE(fs::exists(folder / "polyMesh/points")) << folder;
    const auto boxes = cell_boxes(poly, folder / "polyMesh/points");
    const auto eps = internal_field(folder / "voidfraction");
    ASSERT_EQ(eps.size(), boxes.size());
    // The fixed world positions: the cell of the moved mesh that holds each has
    // the particle's volume (centre model), 1 - V_p / V_cell.
    for (int which = 0; which < 2; ++which) {
      const P& p = which == 0 ? kBelow : kAbove;
      const long c = cell_holding(boxes, p);
      ASSERT_GE(c, 0);
      const double expected = 1 - vp / boxes[c].volume();
      std::printf("t = %g s: (%g, %g, %g) in cell %ld of the moved mesh, eps %.6f (1 - V_p/V_cell %.6f)\n", t, p.x, p.y,
                  p.z, c, eps[c], expected);
      // The cell moves over the window after the particle was located (< 0.2% in volume).
      EXPECT_NEAR(1 - eps[c], 1 - expected, 0.01 * (1 - expected)) << "t = " << t;
      if (which == 0) (below_first < 0 ? below_first : below_last) = c;
    }
    // Tag 2, inside the cube within its radius of the x face: in the cell next to
    // that face at its height.
    const double zc = kCentreZ + kVz * t;
    const long next = cell_holding(boxes, {kHalfSide + 1e-5, 0.001, zc});
    ASSERT_GE(next, 0);
    EXPECT_LT(eps[next], 1.0) << "t = " << t << ": the cell next to the cube's face";
  }
  EXPECT_NE(below_first, below_last) << "the world position crossed into another cell as the mesh moved";

  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const auto outside = m.column("outside"), pv = m.column("particle_volume"), dv = m.column("deposited_volume");
  for (std::size_t i = 0; i < outside.size(); ++i) {
    EXPECT_EQ(outside[i], 2.0) << "window " << i << ": deep in the cube and above the mesh";
    EXPECT_NEAR(pv[i], 3 * vp, 1e-8 * vp) << "window " << i << ": the three located, the one near the face included";
    EXPECT_NEAR(dv[i], pv[i], 1e-8 * pv[i]) << "window " << i;
  }
  EXPECT_NE(read_file(dir / "run/logs/fluid.log")
                .find("1 of 5 particles have their centre in no cell but within their radius of the mesh boundary"),
            std::string::npos);
  // The same particle in the monitors: tag 2, given to the cell next to the face.
  const auto near = m.column("near_boundary");
  ASSERT_EQ(near.size(), outside.size());
  for (std::size_t i = 0; i < near.size(); ++i)
    EXPECT_EQ(near[i], 1.0) << "window " << i << ": tag 2, 0.2 mm inside the cube within its radius of the x face";
}

// Item 3: LIGGGHTS packs 2400 spheres (d 1.5 mm) around the cube; the gaussian
// model with a bandwidth of the boundary-layer cells (0.5 mm, where a particle is
// three cells wide) crowds their volume into the cells at the cube and the walls:
// the solid-fraction cap must hold there, and no volume may be lost.
TEST(BodyInBed, GaussianVoidFractionStaysBelowTheCapNextToTheBody) {
  const fs::path dir = pfc::test::copy_case("body_in_bed", "gaussian");
  edit(dir / "fluid/constant/couplingProperties", R"(voidFractionModel\s+gaussian;)",
       "voidFractionModel gaussian;\ngaussianBandwidth 0.0005;");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const double cap = 0.64;
  const double vp = volume(0.00075);
  const auto m = read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const auto n = m.column("particles"), outside = m.column("outside"), pv = m.column("particle_volume"),
             dv = m.column("deposited_volume"), moved = m.column("moved_volume"), smax = m.column("max_solid_fraction");
  ASSERT_FALSE(n.empty());
  for (std::size_t i = 0; i < n.size(); ++i) {
    std::printf("window %zu: %.0f particles, max solid fraction %.6f, moved by the cap %.4e m3 of %.4e m3\n", i, n[i],
                smax[i], moved[i], pv[i]);
    EXPECT_EQ(n[i], 2400.0);
    EXPECT_EQ(outside[i], 0.0);
    EXPECT_NEAR(pv[i], 2400 * vp, 1e-8 * pv[i]) << "window " << i;
    EXPECT_NEAR(dv[i], pv[i], 1e-8 * pv[i]) << "window " << i << ": volume conserved by the kernel and the cap";
    EXPECT_LE(smax[i], cap * (1 + 1e-9)) << "window " << i;
    EXPECT_GT(moved[i], 0.01 * pv[i]) << "window " << i << ": the cap had work to do";
  }
  // The cells on the cube's surface, from the written field: bounded, and reached
  // by the packing.
  const fs::path last = dir / "fluid" / fmt_time(m.column("time").back());
  const auto eps = internal_field(last / "voidfraction");
  const std::string boundary = read_file(dir / "fluid/constant/polyMesh/boundary");
  std::smatch b;
  ASSERT_TRUE(std::regex_search(boundary, b, std::regex(R"(body\s*\{[^}]*nFaces\s+(\d+);[^}]*startFace\s+(\d+);)")));
  const auto owner = read_numbers(dir / "fluid/constant/polyMesh/owner");
  const std::size_t nf = std::stoul(b[1].str()), start = std::stoul(b[2].str());
  double most = 0;
  for (std::size_t f = start; f < start + nf; ++f)
    most = std::max(most, 1 - eps.at(static_cast<std::size_t>(owner[f])));
  std::printf("largest solid fraction in the cells on the cube's surface %.6f\n", most);
  EXPECT_LE(most, cap * (1 + 1e-9));
  EXPECT_GT(most, 0.3) << "the packing reaches the cube";
}

// Item 4: a DEM STL that is not the body patch's (shifted 1 mm) stops the run
// before the first window, naming both files, the boxes and the fix.
TEST(BodyInBed, WallMeshThatDoesNotMatchTheBodyPatchIsRefused) {
  const fs::path dir = pfc::test::copy_case("body_in_bed", "wallmesh");
  std::string stl = read_file(dir / "dem/cube.stl");
  stl = std::regex_replace(stl, std::regex(R"(0\.028\b)"), "0.029");
  stl = std::regex_replace(stl, std::regex(R"(0\.032\b)"), "0.033");
  std::ofstream(dir / "dem/cube_shifted.stl") << stl;
  edit(dir / "fluid/constant/couplingProperties", R"(wallMesh\s+"../dem/cube.stl";)",
       "wallMesh \"../dem/cube_shifted.stl\";");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  for (const char* part :
       {"couplingProperties: body { wallMesh \"../dem/cube_shifted.stl\"; }: the DEM's wall mesh",
        "dem/cube_shifted.stl spans (", "the fluid's body patch 'body' (",
        "constant/polyMesh/boundary, mirror images included) spans (-0.002 -0.002 0.028) to (0.002 0.002 0.032)",
        "they differ by 0.001 m at z", "more than wallMeshTolerance 4e-05 m (the default, 1% of the body's size)",
        "give the STL the DEM script reads"})
    EXPECT_NE(r.output.find(part), std::string::npos) << part << "\n" << r.output;
  EXPECT_EQ(r.output.find("window 0 (t = 0 s)"), std::string::npos) << "stopped before the first window";
}
