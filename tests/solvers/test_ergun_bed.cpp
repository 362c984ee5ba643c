// SPDX-License-Identifier: GPL-3.0-or-later
// cases/ergun_bed with the real solvers (about 3 min): 10,000 spheres poured and
// settled in LIGGGHTS, gas ramped through them in pfcFluidFoam. The case's check
// compares the pressure drop with Ergun's equation (the reference, with the
// porosity and height the DEM measures; 5% below U_mf as 10-window means) and with
// the bed's buoyant weight above U_mf (3%); this test runs the case and the check
// and asserts both figures, so a regression names the number that moved.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <regex>

#include "solver_test_support.hpp"

using namespace pfc::test;

TEST(ErgunBed, PressureDropFollowsErgunThenCarriesTheBed) {
  const fs::path dir = copy_case_inputs("ergun_bed", "run", {"case.yaml", "check"});
  const PfcRun run = run_pfc(dir / "case.yaml");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const PfcRun check = run_check(dir);
  const std::string& report = check.output;

  const double below = number_after(report, R"(slip velocity, 10-window means .*; largest ([0-9.]+)%)");
  const double plateau = number_after(report, R"(= ([0-9.]+) x bed weight)");
  EXPECT_LE(below, 5.0) << "largest error of the pressure drop against Ergun below U_mf [%]";
  EXPECT_NEAR(plateau, 1.0, 0.03) << "pressure drop above U_mf over the bed's buoyant weight";
  EXPECT_EQ(check.exit_code, 0) << report;
  keep_if_failed(dir, HasFailure(), "ergun_bed");
}
