// PISO correctors beyond nCorrectors while a step is not converged
// (fluid_adapter/extraCorrectors.H: PIMPLE maxCorrectors, correctorTolerance),
// with the real pfcFluidFoam on cases/distributor_split shortened to one window
// of 10 fluid steps (a few seconds each): how many correctors the steps took
// (the monitors' p_correctors) with a tolerance no step meets and with one every
// step meets, and the combinations that are refused before the first window.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "solver_test_support.hpp"

using namespace pfc::test;

namespace {

// The case, one window long, with `pimple` instead of its "nCorrectors 2;".
fs::path corrector_case(const std::string& tag, const std::string& pimple) {
  const fs::path dir = copy_case("distributor_split", "correctors-" + tag);
  edit(dir / "case.yaml", R"(end: 0\.3)", "end: 0.05");
  edit(dir / "fluid" / "system" / "fvSolution", R"(nCorrectors\s+2;)", pimple);
  return dir;
}

double most_correctors(const fs::path& dir) {
  const auto column = read_csv(dir / "fluid" / "postProcessing" / "pfc" / "monitors.csv").column("p_correctors");
  return column.empty() ? -1 : *std::max_element(column.begin(), column.end());
}

}  // namespace

TEST(ExtraCorrectors, AStepCorrectsUntilItsResidualIsBelowTheTolerance) {
  // A tolerance no residual meets: every step does maxCorrectors.
  const fs::path never = corrector_case("never", "nCorrectors 2; maxCorrectors 4; correctorTolerance 1e-100;");
  const PfcRun a = run_pfc(never / "case.yaml");
  ASSERT_EQ(a.exit_code, 0) << a.output;
  EXPECT_EQ(most_correctors(never), 4);
  // One every residual meets: nCorrectors, as without the keys.
  const fs::path always = corrector_case("always", "nCorrectors 2; maxCorrectors 4; correctorTolerance 1e100;");
  const PfcRun b = run_pfc(always / "case.yaml");
  ASSERT_EQ(b.exit_code, 0) << b.output;
  EXPECT_EQ(most_correctors(always), 2);
  const fs::path plain = corrector_case("plain", "nCorrectors 2;");
  const PfcRun c = run_pfc(plain / "case.yaml");
  ASSERT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(most_correctors(plain), 2);
  keep_if_failed(never, HasFailure(), "extra_correctors");
}

TEST(ExtraCorrectors, CombinationsThatCannotBeHonouredAreRefusedNamingTheKey) {
  const struct {
    const char* tag;
    const char* pimple;
    const char* message;
  } cases[] = {
      {"fewer", "nCorrectors 2; maxCorrectors 1; correctorTolerance 1e-3;",
       "system/fvSolution: PIMPLE maxCorrectors 1 is fewer than nCorrectors 2"},
      {"notol", "nCorrectors 2; maxCorrectors 4;",
       "system/fvSolution: PIMPLE maxCorrectors 4 without a correctorTolerance above 0"},
      {"nomax", "nCorrectors 2; correctorTolerance 1e-3;",
       "system/fvSolution: PIMPLE correctorTolerance 0.001 without maxCorrectors above nCorrectors 2"},
  };
  for (const auto& k : cases) {
    const fs::path dir = corrector_case(k.tag, k.pimple);
    const PfcRun run = run_pfc(dir / "case.yaml");
    EXPECT_NE(run.exit_code, 0) << k.tag;
    EXPECT_NE(run.output.find(k.message), std::string::npos) << k.message << "\n" << run.output;
  }
}
