// Schiller-Naumann drag (laws/schiller_naumann.cpp): single sphere,
// Cd = 24/Re (1 + 0.15 Re^0.687) below Re = 1000, 0.44 above, no voidage
// correction. Hand computations in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::DragInput;
using pfc::models::make_drag_law;

constexpr double kRel = 2e-6;
// Water and a 1 mm sphere: Re = rho d |u-v| / mu = 1000 |u-v|, 3 pi mu d = 9.424778e-6 N s/m.
DragInput water(double slip, double eps = 1.0) { return {eps, 1e-3, 1000.0, 1e-3, slip}; }

TEST(DragLawSchillerNaumann, HandComputedBelowRe1000) {
  const auto law = make_drag_law("schiller_naumann");
  // |u-v| = 0.01 m/s: Re = 1000 * 1e-3 * 0.01 / 1e-3 = 10
  //   10^0.687 = exp(0.687 * 2.302585) = exp(1.581876) = 4.864072
  //   f = Cd Re / 24 = 1 + 0.15 * 4.864072 = 1.729611
  //   Ksl = 3 pi mu d f = 9.424778e-6 * 1.729611 = 1.630120e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.01)), 1.630120e-5, kRel * 1.630120e-5);
}

TEST(DragLawSchillerNaumann, HandComputedAboveRe1000) {
  const auto law = make_drag_law("schiller_naumann");
  // |u-v| = 2 m/s: Re = 2000 > 1000, Cd = 0.44
  //   Ksl = Cd rho/2 (pi d^2/4) |u-v| = pi/8 * 0.44 * 1000 * 1e-6 * 2
  //       = 0.3926991 * 0.44 * 2e-3 = 3.455752e-4 N s/m
  EXPECT_NEAR(law->ksl(water(2.0)), 3.455752e-4, kRel * 3.455752e-4);
}

TEST(DragLawSchillerNaumann, TendsToStokesAsReGoesToZero) {
  const auto sn = make_drag_law("schiller_naumann");
  const auto stokes = make_drag_law("stokes");
  EXPECT_DOUBLE_EQ(sn->ksl(water(0.0)), stokes->ksl(water(0.0)));
  // Re = 1e-6: f - 1 = 0.15 * (1e-6)^0.687 = 0.15 * 7.55e-5 = 1.13e-5
  EXPECT_NEAR(sn->ksl(water(1e-9)) / stokes->ksl(water(1e-9)), 1.0, 2e-5);
  // Re = 0.01: f = 1 + 0.15 * 0.01^0.687 = 1 + 0.15 * 0.04226686 = 1.006340
  EXPECT_NEAR(sn->ksl(water(1e-5)) / stokes->ksl(water(1e-5)), 1.006340, 1e-6);
}

TEST(DragLawSchillerNaumann, NoVoidageCorrection) {
  const auto law = make_drag_law("schiller_naumann");
  for (double slip : {0.0, 0.01, 2.0})
    for (double eps : {0.9, 0.6, 0.4}) EXPECT_DOUBLE_EQ(law->ksl(water(slip, eps)), law->ksl(water(slip)));
}

TEST(DragLawSchillerNaumann, SmallStepAtRe1000) {
  const auto law = make_drag_law("schiller_naumann");
  // Just below: f = 1 + 0.15 * 1000^0.687 = 1 + 0.15 * 115.0800 = 18.26201;
  // above: 0.44 * 1000 / 24 = 18.33333: a 0.4 % step up, 18.33333 / 18.26201 = 1.003906
  // (docs/drag-laws.md).
  const double below = law->ksl(water(1.0 - 1e-9));
  const double above = law->ksl(water(1.0));
  EXPECT_GT(above, below);
  EXPECT_NEAR(above / below, 1.003906, 1e-6);
}

}  // namespace
