// A fluid solution that diverges stops the run with one message naming the sync
// point and what to change (fluid_adapter/divergenceGuard.H, pEqn.H's distributor
// plate), instead of running on with nonsense in its fields. The real pfcFluidFoam
// on cases/distributor_split made to diverge in a few seconds: one PISO corrector
// and steps 2 or 10 times its own, Courant numbers of 10-100 at the first window.
#include <gtest/gtest.h>

#include <string>

#include "solver_test_support.hpp"

using namespace pfc::test;

namespace {

// The case with one PISO corrector, PBiCGStab for U (the smoother dies of a
// floating-point exception first) and fluid steps of `dt` [s] (a divisor of its
// 0.05 s window).
fs::path diverging_case(const std::string& tag, const std::string& dt) {
  const fs::path dir = copy_case("distributor_split", "divergence-" + tag);
  edit(dir / "fluid" / "system" / "fvSolution", R"(nCorrectors\s+2;)", "nCorrectors 1;");
  edit(dir / "fluid" / "system" / "fvSolution", R"(solver smoothSolver; smoother symGaussSeidel;)",
       "solver PBiCGStab; preconditioner DILU;");
  edit(dir / "fluid" / "system" / "controlDict", R"(deltaT\s+5e-3;)", "deltaT " + dt + ";");
  edit(dir / "case.yaml", R"(dt: 5\.0e-3)", "dt: " + dt);
  return dir;
}

}  // namespace

TEST(FluidDivergence, AContinuityErrorFarAboveRoundOffStopsTheRun) {
  // Steps of one window: Courant 9 in the first window, 3e5 in the fourth.
  const fs::path dir = diverging_case("continuity", "0.05");
  const PfcRun r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the fluid's solution diverged at sync point 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("above maxContinuityError 0.001"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("raise nCorrectors (or maxCorrectors) in"), std::string::npos) << r.output;
  // The windows before it are in the monitors, none of them past the limit.
  const auto errors = read_csv(dir / "fluid" / "postProcessing" / "pfc" / "monitors.csv").column("continuity_error");
  ASSERT_EQ(errors.size(), 3u);
  for (const double e : errors) EXPECT_LE(e, 1e-3);
}

TEST(FluidDivergence, ADistributorPlateWhosePlenumPressurePassesLessGasStopsTheRun) {
  // Steps of a fifth of the window: the continuity error passes 1e-3 at 0.06 s,
  // and with the guard's limit raised out of the way the plate's combination of
  // two plenum pressures fails a step later.
  const fs::path dir = diverging_case("plate", "0.01");
  edit(dir / "fluid" / "system" / "fvSolution", R"(nCorrectors 1;)", "nCorrectors 1; maxContinuityError 1e300;");
  const PfcRun r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("the fluid's solution diverged at sync point 1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("on the distributor plate 'inlet' a plenum pressure raised"), std::string::npos) << r.output;
}

TEST(FluidDivergence, AMaxContinuityErrorNotAboveZeroIsRefused) {
  const fs::path dir = copy_case("distributor_split", "divergence-limit");
  edit(dir / "fluid" / "system" / "fvSolution", R"(nCorrectors\s+2;)", "nCorrectors 2; maxContinuityError 0;");
  const PfcRun r = run_pfc(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("fvSolution: PIMPLE maxContinuityError 0 must be above 0"), std::string::npos) << r.output;
}
