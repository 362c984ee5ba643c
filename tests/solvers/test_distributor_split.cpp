// SPDX-License-Identifier: GPL-3.0-or-later
// cases/distributor_split with the real pfcFluidFoam (a few seconds): two plane
// channels fed through one distributor plate (pfcDistributorPressure), outlet B
// above outlet A. The reference is the plate's linear law and plane Poiseuille
// flow, u_A - u_B = dP/(R + k) (the case's README); the check also asserts that
// the mean inflow is the plate's and that every face follows its law. The bad
// inputs the condition refuses are tested here too.
#include <gtest/gtest.h>

#include "solver_test_support.hpp"

using namespace pfc::test;

TEST(DistributorSplit, PlateSharesTheFlowAsItsLawAndPoiseuilleSay) {
  const fs::path dir = copy_case("distributor_split", "run");
  const PfcRun run = run_pfc(dir / "case.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const PfcRun check = run_check(dir);
  const std::string& report = check.output;
  const double split = number_after(report, R"(dP/\(R \+ k\) = [-+.e0-9]+: ([-+.0-9]+)%)");
  const double mean = number_after(report, R"(against meanVelocity [-+.e0-9]+: ([-+.e0-9]+) relative)");
  const double law = number_after(report, R"(largest error ([-+.e0-9]+) of meanVelocity)");
  EXPECT_LE(std::abs(split), 2.0) << "split against dP/(R + k) [%]";
  EXPECT_LE(mean, 1e-9) << "mean inflow against meanVelocity, relative";
  EXPECT_LE(law, 1e-9) << "plate law on the faces, relative to meanVelocity";
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "distributor_split");
}

TEST(DistributorSplit, PlateWithoutPressureDropIsRefused) {
  const fs::path dir = copy_case("distributor_split", "nodrop");
  edit(dir / "fluid/0/p", R"(pressureDrop 1\.2;)", "pressureDrop 0;");
  const PfcRun run = run_pfc(dir / "case.yaml");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("0/p: patch 'inlet' (type pfcDistributorPressure): pressureDrop 0 m2/s2 must be positive"),
            std::string::npos)
      << run.output;
}

// U on the plate must be the fixed mean inflow (docs/fluid-adapter.md says why).
TEST(DistributorSplit, PlateWhoseVelocityIsNotItsMeanInflowIsRefused) {
  const fs::path dir = copy_case("distributor_split", "zerograd");
  edit(dir / "fluid/0/U", R"(inlet     \{ type fixedValue; value uniform \(0 0\.01 0\); \})",
       "inlet     { type zeroGradient; }");
  const PfcRun run = run_pfc(dir / "case.yaml");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("0/U: patch 'inlet' (zeroGradient) brings in"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("but p there is pfcDistributorPressure with meanVelocity 0.01 m/s; give U the plate's "
                            "mean inflow there"),
            std::string::npos)
      << run.output;
}

// Each plate's plenum pressure is solved with p (pEqn.H); two plates would
// couple theirs, so the inlet split in two plate patches is refused.
TEST(DistributorSplit, TwoPlatesAreRefused) {
  const fs::path dir = copy_case("distributor_split", "twoplates");
  edit(dir / "fluid/system/blockMeshDict", R"(inlet     \{ type patch; faces \(\(0 1 5 4\) \(8 9 13 12\)\); \})",
       "inletA { type patch; faces ((0 1 5 4)); }\n    inletB { type patch; faces ((8 9 13 12)); }");
  edit(dir / "fluid/0/U", R"(inlet     \{)", "\"inlet.*\" {");
  edit(dir / "fluid/0/p", R"(inlet     \{)", "\"inlet.*\" {");
  const PfcRun run = run_pfc(dir / "case.yaml");
  EXPECT_NE(run.exit_code, 0);
  EXPECT_NE(run.output.find("patches 'inletA' and 'inletB' are both pfcDistributorPressure; one distributor plate "
                            "per mesh"),
            std::string::npos)
      << run.output;
}
