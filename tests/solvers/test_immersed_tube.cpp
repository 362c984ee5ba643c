// The beds with an immersed tube (paper section 3.3, cases/immersed_tube_fixed and
// cases/immersed_tube_free) with the real programs, short runs, each followed by the
// case's own check (which exits 1 when a requirement fails):
//  - fixed tube: pfcFluidFoam + pfc-liggghts, 20,000 particles settled for 0.3 s in
//    the DEM script, then 0.1 s of gas (about 3.5-4 minutes here): the run's
//    bookkeeping (all particles in the mesh, Newton's third law, the void fraction
//    bounded by the packing limit in the thin cells on the tube), the gas momentum per
//    window (the gas pays what the particles and the tube get) and the paper's
//    Fig. 11a (the flow divides around the tube: slow particles below it, fast in the
//    gaps beside it);
//  - free tube with particles: pfc-liggghts (integrating the tube, sub-cycled with the
//    DEM, and moving its wall mesh) + pfcFluidFoam (the mesh moving with the tube),
//    settling then 0.1 s (about 3 minutes): the fluid's and the DEM's meshes follow the
//    tube, the tube's momentum balances, the fluid force stays
//    below the tube's weight (the paper's Fig. 13d), the gas momentum balances, and the
//    tube of the particles' density sinks into the bed;
//  - free tube without particles: pfc-rigidbody + pfcFluidFoam, the mesh moving with
//    the tube (about 30 s): the tube falls through the air as in vacuum within 3%,
//    the mesh follows it to round-off and freezes only near the distributor, the tube
//    bounces, its momentum balances per window; thrown sideways (about 35 s), it
//    bounces off both side walls and the distributor;
//  - the fixed tube in a packed bed that does not move (cases/tube_packed_bed, about
//    20 s): the gas's force on the tube against potential (Darcy) flow past a
//    cylinder between two walls.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "solver_test_support.hpp"

using namespace pfc::test;

namespace {

// The input files of cases/<name> in the temporary folder (symbolic links copied as
// the files they name): the case files, body inputs, check and its module, the mesh
// and STL generators, the LIGGGHTS scripts, fluid/0, fluid/system and fluid/constant's
// dictionaries; no output of earlier runs.
fs::path copy_tube_case(const std::string& name, const std::string& tag) {
  const fs::path src = fs::path(PFC_SOURCE_DIR) / "cases" / name;
  const fs::path dir = fresh_case_dir(name, tag);
  const auto copy_files = [&](const fs::path& from, const fs::path& to, auto keep) {
    fs::create_directories(to);
    for (const auto& e : fs::directory_iterator(from))
      if (fs::is_regular_file(e.path()) && keep(e.path())) fs::copy_file(e.path(), to / e.path().filename());
  };
  copy_files(src, dir, [](const fs::path& p) {
    const std::string n = p.filename().string();
    return (p.extension() == ".yaml" && n.rfind("body_", 0) != 0) || n == "check" || n == "tube_bed.py";
  });
  copy_files(src / "mesh", dir / "mesh", [](const fs::path& p) { return p.extension() == ".py"; });
  copy_files(src / "dem", dir / "dem",
             [](const fs::path& p) { return p.extension() == ".liggghts" || p.extension() == ".py"; });
  copy_files(src / "fluid" / "0", dir / "fluid" / "0", [](const fs::path&) { return true; });
  copy_files(src / "fluid" / "system", dir / "fluid" / "system",
             [](const fs::path& p) { return p.filename() != "blockMeshDict"; });
  copy_files(src / "fluid" / "constant", dir / "fluid" / "constant", [](const fs::path&) { return true; });
  for (const char* script : {"check", "mesh/make_blockmesh.py", "dem/make_tube_stl.py"})
    if (fs::exists(dir / script)) fs::permissions(dir / script, fs::perms::owner_exec, fs::perm_options::add);
  return dir;
}

}  // namespace

TEST(ImmersedTubeFixed, ShortRunBalancesAndTheFlowDividesAroundTheTube) {
  const fs::path dir = copy_tube_case("immersed_tube_fixed", "short");
  const PfcRun run = run_pfc(dir / "case.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("left out: fixed body: no rigid-body process"), std::string::npos) << run.output;

  const PfcRun check = run_check(dir, "case.yaml");
  const std::string& report = check.output;
  EXPECT_LE(number_after(report, R"(largest relative error of drag sent vs momentum source ([-+0-9.eE]+))"), 1e-10);
  EXPECT_EQ(number_after(report, R"(outside the mesh at most (\d+))"), 0);
  EXPECT_LE(number_after(report, R"(solid fraction: largest in \d+ snapshots ([0-9.]+))"), 0.64 + 1e-9);
  EXPECT_LE(number_after(report, R"(in the cells on the tube ([0-9.]+))"), 0.64 + 1e-9);
  EXPECT_LE(std::abs(number_after(report, R"(per window after 10 ms: mean ([-+0-9.]+) W)")), 0.01)
      << "gas momentum: (F_particles + F_tube) - (dP A - rho_f g V_gas), mean over the windows [W]";
  const double below = number_after(report, R"(right below the tube ([0-9.]+) m/s)");
  const double gaps = number_after(report, R"(in the gaps beside it ([0-9.]+) m/s)");
  EXPECT_LT(below, gaps) << "Fig. 11a: the particles below the tube move slower than those in the gaps";
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "immersed_tube");
}

TEST(ImmersedTubeFree, ShortRunTheTubeSinksIntoTheBed) {
  const fs::path dir = copy_tube_case("immersed_tube_free", "short");
  const PfcRun run = run_pfc(dir / "case.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const PfcRun check = run_check(dir, "case.yaml");
  const std::string& report = check.output;
  EXPECT_LE(number_after(report, R"(in the (?:\d+) windows it followed ([-+0-9.eE]+) m)"), 1e-9);
  EXPECT_LE(number_after(report, R"(without wall contact ([-+0-9.eE]+) m g dt)"), 1e-6);
  EXPECT_LT(number_after(report, R"(\|F_fluid\| / m g from the fluid's window 1 on: mean [0-9.]+, largest ([0-9.]+))"),
            1.0)
      << "the paper's Fig. 13d: the fluid force on the tube stays below its weight";
  EXPECT_LE(number_after(report, R"(the tube's centre \(trajectory\) at the windows' ends ([-+0-9.eE]+) m)"), 1e-9)
      << "the DEM's wall mesh is where the tube is";
  EXPECT_NE(run.output.find("a moving body (integrated by dem)"), std::string::npos) << run.output;
  EXPECT_LE(std::abs(number_after(report, R"(gas momentum: .*? mean ([-+0-9.]+) W)")), 0.01);
  EXPECT_GE(number_after(report, R"(it went ([0-9.]+) mm down)"), 5.0);
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "immersed_tube");
}

TEST(ImmersedTubeFree, WithoutParticlesTheTubeFallsAndTheMeshFollows) {
  const fs::path dir = copy_tube_case("immersed_tube_free", "gas");
  const PfcRun run = run_pfc(dir / "case_gas.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("left out: no particles"), std::string::npos) << run.output;

  const PfcRun check = run_check(dir, "case_gas.yaml");
  const std::string& report = check.output;
  EXPECT_LE(number_after(report, R"(in the (?:\d+) windows it followed ([-+0-9.eE]+) m)"), 1e-9)
      << "distance between the mesh's tube and the tube's pose [m]";
  EXPECT_GT(number_after(report, R"(held short of a wall in (\d+) windows)"), 0)
      << "the mesh holds the tube short of the distributor";
  EXPECT_LE(std::abs(number_after(report, R"(in vacuum [0-9.]+ mm: ([-+0-9.]+)%)")), 3.0)
      << "the drop until the first wall contact against free fall [%]";
  EXPECT_LE(number_after(report, R"(without wall contact ([-+0-9.eE]+) m g dt)"), 1e-6);
  EXPECT_LE(number_after(report, R"(within ([0-9.]+) of the input restitution)"), 0.03)
      << "the bounce off the distributor against the body input's restitution";
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "immersed_tube");
}

// Thrown sideways at 0.6 m/s, the tube hits the right wall, the distributor, the left
// wall and the distributor again: the mesh squeezes and holds it at the side walls as
// at the distributor, and each bounce gives back the input restitution.
TEST(ImmersedTubeFree, ThrownSidewaysItBouncesBetweenTheWalls) {
  const fs::path dir = copy_tube_case("immersed_tube_free", "gas_walls");
  const PfcRun run = run_pfc(dir / "case_gas_walls.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const PfcRun check = run_check(dir, "case_gas_walls.yaml");
  const std::string& report = check.output;
  EXPECT_NE(report.find("4 bounce(s), off the right wall, distributor, left wall, distributor"), std::string::npos)
      << report;
  EXPECT_GT(number_after(report, R"(held short of the left wall in (\d+) windows)"), 0) << report;
  EXPECT_GT(number_after(report, R"(the right wall in (\d+) windows)"), 0) << report;
  EXPECT_LE(number_after(report, R"(in the (?:\d+) windows it followed ([-+0-9.eE]+) m)"), 1e-9)
      << "distance between the mesh's tube and the tube's pose [m]";
  EXPECT_LE(number_after(report, R"(within ([0-9.]+) of the input restitution)"), 0.03);
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "immersed_tube");
}

// A packed bed that does not move (64,928 spheres on a lattice in LIGGGHTS, no time
// integration) with air at Re_p = 1: the drag is linear, so the pressure is harmonic
// and the tube carries 2 G V / (1 - pi^2 a^2 / (12 h^2)), twice the far field's
// gradient times its volume and more for the walls (README.md of the case). The
// check also compares the pressure drop the tube adds to the bed's.
TEST(TubeInPackedBed, TheGasForceIsPotentialFlowPastACylinderBetweenWalls) {
  const fs::path dir = copy_tube_case("tube_packed_bed", "darcy");
  const PfcRun run = run_pfc(dir / "case.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const PfcRun check = run_check(dir, "case.yaml");
  const std::string& report = check.output;
  const double measured = number_after(report, R"(F / \(G V\) = ([0-9.]+) measured)");
  const double reference = number_after(report, R"(measured, ([0-9.]+) potential flow between the walls)");
  EXPECT_NEAR(reference, 2.0 / (1.0 - 3.14159265358979 * 3.14159265358979 * (12.0 / 44.0) * (12.0 / 44.0) / 12.0),
              1e-4);
  EXPECT_NEAR(measured / reference, 1.0, 0.05) << "the tube's force over its volume and the far field's gradient";
  EXPECT_LE(std::abs(number_after(report, R"(the tube's own pressure drop .*? Pa \(([-+0-9.]+)%)")), 5.0) << report;
  EXPECT_LE(number_after(report, R"(differ by ([0-9.]+)%)"), 1.0) << "the far field's gradient below and above";
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "tube_packed_bed");
}
