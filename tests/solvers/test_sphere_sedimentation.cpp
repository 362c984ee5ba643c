// cases/sphere_sedimentation with the real programs (pfc-rigidbody + pfcFluidFoam
// on the moving body-fitted mesh), short: experiment E4 of ten Cate et al. 2002
// on the medium mesh to t = 0.12 s (about 15 s of wall time). The case's check
// compares the sphere's velocity with the measured E4 curve at every measured
// point from 0.08 s on (within 10%); this test runs the case and the check and
// asserts the figure. A second run with a body far lighter than the oil shows
// that the explicit body-fluid coupling, unstable there (added mass), stops with
// the growing quantity named, not with a NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "solver_test_support.hpp"

using namespace pfc::test;

TEST(SphereSedimentation, ShortE4FallFollowsTheMeasuredVelocity) {
  const fs::path dir = copy_case("sphere_sedimentation", "short");
  const PfcRun run = run_pfc(dir / "case-short.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("left out: no particles"), std::string::npos) << run.output;

  const PfcRun check = run_check(dir, "case-short.yaml");
  const std::string& report = check.output;
  const double worst = number_after(report, R"(largest error ([-+0-9.]+)%)");
  EXPECT_LE(std::abs(worst), 10.0) << "largest velocity error against the measured E4 points [%]";
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "sphere_sedimentation");
}

// A sphere of density 96 kg/m3 in the E4 oil (960): density ratio 0.1, added
// mass five times the body's own. The staggered scheme amplifies the fluid's
// answer window after window; the body's instability guard stops the run.
TEST(SphereSedimentation, LightBodyStopsNamingTheGrowingAcceleration) {
  const fs::path dir = copy_case("sphere_sedimentation", "light");
  edit(dir / "body-E4.yaml", R"(density: 1120)", "density: 96");
  edit(dir / "case-short.yaml", R"(end: [0-9.eE+-]+)", "end: 0.1");
  const PfcRun run = run_pfc(dir / "case-short.yaml");
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("participant 'body'"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("acceleration"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("sync point"), std::string::npos) << run.output;
  EXPECT_EQ(run.output.find("nan"), std::string::npos) << run.output;
  keep_if_failed(dir, HasFailure(), "sphere_sedimentation");
}
