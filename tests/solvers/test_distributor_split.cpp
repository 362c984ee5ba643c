// SPDX-License-Identifier: GPL-3.0-or-later
// cases/distributor_split with the real pfcFluidFoam (a few seconds): two plane
// channels fed through one distributor plate (pfcDistributorPressure), outlet B
// above outlet A. The reference is the plate's linear law and plane Poiseuille
// flow, u_A - u_B = dP/(R + k) (the case's README); the check also asserts that
// the mean inflow is the plate's and that every face follows its law. The bad
// inputs the condition refuses are tested here too.
#include <gtest/gtest.h>

#include <cstdio>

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

  // The monitors' Courant number: the largest cell is in the middle of channel A,
  // where plane Poiseuille flow, 6 u (eta - eta^2) across eta = y/h, averages
  // 1.48 u over the cell from eta 0.4 to 0.5 (10 cells across), with u = u_A =
  // meanVelocity + (u_A - u_B)/2; the fluxes go along the channel, so
  // Co = 0.5 sum|phi| dt/V = u_cell dt / dx, dx = 2 mm, dt = 5 ms. Within 5%: the
  // split itself is within 2% of dP/(R + k), and the discrete profile's cell value
  // is nearer the point value at the cell's centre (1.485 u) than the mean.
  const auto monitors = read_csv(dir / "fluid" / "postProcessing" / "pfc" / "monitors.csv");
  const double u_a = 0.01 + 0.5 * 2.5e-3, cell_mean = 6 * ((0.125 - 0.125 / 3) - (0.08 - 0.064 / 3)) / 0.1;
  const double courant = monitors.column("max_courant").back(), expected = cell_mean * u_a * 5e-3 / 2e-3;
  std::printf("largest Courant number %.5f, Poiseuille's %.5f: %+.2f%%\n", courant, expected,
              100 * (courant / expected - 1));
  EXPECT_NEAR(courant, expected, 0.05 * expected) << "largest Courant number of the last window";
  keep_if_failed(dir, HasFailure(), "distributor_split");
}

// The case with its edits (file, pattern, replacement) stops before its first
// window with every one of `messages` in its output.
struct Edit {
  const char* file;
  const char* pattern;
  const char* replacement;
};
void expect_refused(const std::string& tag, std::initializer_list<Edit> edits,
                    std::initializer_list<const char*> messages) {
  const fs::path dir = copy_case("distributor_split", tag);
  for (const Edit& e : edits) edit(dir / e.file, e.pattern, e.replacement);
  const PfcRun run = run_pfc(dir / "case.yaml");
  EXPECT_NE(run.exit_code, 0);
  for (const char* m : messages) EXPECT_NE(run.output.find(m), std::string::npos) << m << "\n" << run.output;
}

TEST(DistributorSplit, PlateWithoutPressureDropIsRefused) {
  expect_refused("nodrop", {{"fluid/0/p", R"(pressureDrop 1\.2;)", "pressureDrop 0;"}},
                 {"0/p: patch 'inlet' (type pfcDistributorPressure): pressureDrop 0 m2/s2 must be positive"});
}

// U on the plate must be the fixed mean inflow (docs/fluid-adapter.md says why).
TEST(DistributorSplit, PlateWhoseVelocityIsNotItsMeanInflowIsRefused) {
  expect_refused("zerograd",
                 {{"fluid/0/U", R"(inlet     \{ type fixedValue; value uniform \(0 0\.01 0\); \})",
                   "inlet     { type zeroGradient; }"}},
                 {"0/U: patch 'inlet' (zeroGradient) brings in",
                  "but p there is pfcDistributorPressure with meanVelocity 0.01 m/s; give U the plate's mean inflow "
                  "there"});
}

// Each plate's plenum pressure is solved with p (pEqn.H); two plates would
// couple theirs, so the inlet split in two plate patches is refused.
TEST(DistributorSplit, TwoPlatesAreRefused) {
  expect_refused("twoplates",
                 {{"fluid/system/blockMeshDict", R"(inlet     \{ type patch; faces \(\(0 1 5 4\) \(8 9 13 12\)\); \})",
                   "inletA { type patch; faces ((0 1 5 4)); }\n    inletB { type patch; faces ((8 9 13 12)); }"},
                  {"fluid/0/U", R"(inlet     \{)", "\"inlet.*\" {"},
                  {"fluid/0/p", R"(inlet     \{)", "\"inlet.*\" {"}},
                 {"patches 'inletA' and 'inletB' are both pfcDistributorPressure; one distributor plate per mesh"});
}
