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
  edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005)", "create_atoms 1 single 0.005 0.058 0.005");
  edit(dir / "fluid/constant/couplingProperties", R"(outsideParticles\s+\w+;)", "outsideParticles stop;");
  const auto r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("1 of 1 particles lie outside the fluid mesh at sync point 0"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("outsideParticles stop"), std::string::npos) << r.output;
}

TEST(FluidAdapterErrors, ParticlesOutsideTheMeshAreCountedInTheMonitorsWhenWarned) {
  const auto dir = copy_case("settling_sphere", "outside-warn");
  edit(dir / "dem/in.liggghts", R"(block 0 0.01 0 0.05 0 0.01)", "block 0 0.01 0 0.06 0 0.01");
  edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005)", "create_atoms 1 single 0.005 0.058 0.005");
  edit(dir / "case.yaml", R"(end: [0-9.eE+-]+)", "end: 0.02");
  const auto r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string monitors = pfc::test::read_file(dir / "fluid/postProcessing/pfc/monitors.csv");
  // time,window,particles,outside,...: the first windows have the particle above the mesh.
  EXPECT_NE(monitors.find("\n0.001,0,1,1,"), std::string::npos) << monitors.substr(0, 600);
  const std::string log = pfc::test::read_file(dir / "run/logs/fluid.log");
  EXPECT_NE(log.find("particles lie outside the fluid mesh"), std::string::npos);
}
