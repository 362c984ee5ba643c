// Bad input to pfcFluidFoam stops the run with one message naming the file,
// key or sync point and the fix (issue: CFD step that does not fit the window,
// particles outside the fluid mesh, unknown model names).
#include <gtest/gtest.h>

#include "solver_test_support.hpp"

using pfc::test::copy_case;
using pfc::test::edit;
using pfc::test::run_pfc;

TEST(FluidAdapterErrors, DeltaTThatDoesNotFitTheWindowStopsBeforeTheFirstWindow) {
  const auto dir = copy_case("settling_sphere", "deltat");
  edit(dir / "fluid/system/controlDict", R"(deltaT\s+1e-3;)", "deltaT 2e-3;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("system/controlDict: deltaT 0.002 s, but the case file gives this participant dt = 0.001 s"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("set deltaT 0.001;"), std::string::npos) << r.output;
}

TEST(FluidAdapterErrors, UnknownDragLawIsNamedWithTheKnownOnes) {
  const auto dir = copy_case("settling_sphere", "draglaw");
  edit(dir / "fluid/constant/couplingProperties", R"(dragLaw\s+\w+;)", "dragLaw stokez;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("stokez"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("schiller_naumann"), std::string::npos) << "the known laws are listed:\n" << r.output;
}

TEST(FluidAdapterErrors, UnknownVoidFractionModelIsNamedWithTheKnownOnes) {
  const auto dir = copy_case("settling_sphere", "vfmodel");
  edit(dir / "fluid/constant/couplingProperties", R"(voidFractionModel\s+\w+;)", "voidFractionModel center;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("voidFractionModel 'center' is unknown; known models: centre, divided, gaussian"),
            std::string::npos)
      << r.output;
}

TEST(FluidAdapterErrors, UnknownInterpolationIsNamedWithTheKnownOnes) {
  const auto dir = copy_case("settling_sphere", "interpolation");
  edit(dir / "fluid/constant/couplingProperties", R"(voidFractionModel\s+\w+;)",
       "voidFractionModel centre;\ninterpolation cellPoint;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("couplingProperties: interpolation 'cellPoint' is unknown; use cell"), std::string::npos)
      << r.output;
}

// The DEM box reaches 10 mm above the fluid mesh; the particle starts there.
TEST(FluidAdapterErrors, ParticlesOutsideTheMeshAreReportedAndStopTheRunWhenAsked) {
  const auto dir = copy_case("settling_sphere", "outside");
  edit(dir / "dem/in.liggghts", R"(block 0 0.01 0 0.05 0 0.01)", "block 0 0.01 0 0.06 0 0.01");
  edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005)",
       "create_atoms 1 single 0.005 0.058 0.005");
  edit(dir / "fluid/constant/couplingProperties", R"(outsideParticles\s+\w+;)", "outsideParticles stop;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("1 of 1 particles lie outside the fluid mesh at sync point 0"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("outsideParticles stop"), std::string::npos) << r.output;
}

// outsideParticles remove: the fluid sends the tags of the particles outside its mesh
// (particle_removals), pfc-liggghts --remove-outside deletes them; the run goes on
// with the others.
TEST(FluidAdapterErrors, ParticlesOutsideTheMeshAreRemovedWhenAsked) {
  const auto dir = copy_case("settling_sphere", "outside-remove");
  pfc::test::make_one_of_two_particles_removed_outside(dir);
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string dem = pfc::test::read_file(dir / "run/logs/dem.log");
  EXPECT_NE(dem.find("removed 1 particle(s) outside the fluid mesh (1 so far), 1 left"), std::string::npos) << dem;
  EXPECT_NE(dem.find("1 particles at the end"), std::string::npos) << dem;
  // time,window,particles,outside,...: window 0 saw both, one outside; window 2 only the inner one.
  const std::string monitors = pfc::test::read_file(dir / "fluid/postProcessing/pfc/monitors.csv");
  EXPECT_NE(monitors.find("\n0.001,0,2,1,"), std::string::npos) << monitors.substr(0, 600);
  EXPECT_NE(monitors.find("\n0.003,2,1,0,"), std::string::npos) << monitors.substr(0, 800);
}

// Removal needs the field in the case file; without it the handshake names the difference.
TEST(FluidAdapterErrors, RemovingOutsideParticlesWithoutTheFieldInTheCaseFileIsRefused) {
  const auto dir = copy_case("settling_sphere", "outside-remove-nofield");
  edit(dir / "fluid/constant/couplingProperties", R"(outsideParticles\s+\w+;)", "outsideParticles remove;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("particle_removals"), std::string::npos) << r.output;
}

TEST(FluidAdapterErrors, ParticlesOutsideTheMeshAreCountedInTheMonitorsWhenWarned) {
  const auto dir = copy_case("settling_sphere", "outside-warn");
  edit(dir / "dem/in.liggghts", R"(block 0 0.01 0 0.05 0 0.01)", "block 0 0.01 0 0.06 0 0.01");
  edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005)",
       "create_atoms 1 single 0.005 0.058 0.005");
  edit(dir / "case.yaml", R"(end: [0-9.eE+-]+)", "end: 0.02");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string monitors = pfc::test::read_file(dir / "fluid/postProcessing/pfc/monitors.csv");
  // time,window,particles,outside,...: the first windows have the particle above the mesh.
  EXPECT_NE(monitors.find("\n0.001,0,1,1,"), std::string::npos) << monitors.substr(0, 600);
  const std::string log = pfc::test::read_file(dir / "run/logs/fluid.log");
  EXPECT_NE(log.find("particles lie outside the fluid mesh"), std::string::npos);
}
