// Ergun / Wen-Yu drag (laws/ergun_wen_yu.cpp), He, Bayly & Hassanpour eq. 10:
// Ergun below eps = 0.8, Wen & Yu (eps^-2.65, Schiller-Naumann Cd of the
// superficial Re) from 0.8 up. Hand computations in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::beta_from_ksl;
using pfc::models::DragInput;
using pfc::models::make_drag_law;

constexpr double kRel = 2e-6;
// Water and a 1 mm sphere: V_p = pi/6 1e-9 = 5.235988e-10 m3, 3 pi mu d = 9.424778e-6 N s/m.
DragInput water(double slip, double eps) { return {eps, 1e-3, 1000.0, 1e-3, slip}; }

TEST(DragLawErgunWenYu, HandComputedErgun) {
  const auto law = make_drag_law("ergun_wen_yu");
  // eps = 0.6, |u-v| = 0.01 m/s:
  //   viscous  150 mu (1-eps) / (eps d^2) = 150 * 1e-3 * 0.4 / (0.6 * 1e-6) = 1.0e5   [kg/(m3 s)]
  //   inertial 1.75 rho |u-v| / d         = 1.75 * 1000 * 0.01 / 1e-3    = 1.75e4
  //   Ksl = V_p (1.0e5 + 1.75e4) = 5.235988e-10 * 117500 = 6.152286e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.01, 0.6)), 6.152286e-5, kRel * 6.152286e-5);
}

TEST(DragLawErgunWenYu, ErgunBetaIsPaperEquation10) {
  // beta = 150 mu (1-eps)^2 / (eps d^2) + 1.75 (1-eps) rho |u-v| / d
  //      = 150 * 1e-3 * 0.16 / (0.6 * 1e-6) + 1.75 * 0.4 * 1000 * 0.01 / 1e-3 = 40000 + 7000 = 47000
  const auto law = make_drag_law("ergun_wen_yu");
  EXPECT_NEAR(beta_from_ksl(law->ksl(water(0.01, 0.6)), 0.6, 1e-3), 47000.0, 1e-9 * 47000.0);
}

TEST(DragLawErgunWenYu, HandComputedWenYu) {
  const auto law = make_drag_law("ergun_wen_yu");
  // eps = 0.9, |u-v| = 0.01 m/s: Re = eps rho d |u-v| / mu = 0.9 * 1000 * 1e-3 * 0.01 / 1e-3 = 9
  //   9^0.687 = 4.524438, Cd Re / 24 = 1 + 0.15 * 4.524438 = 1.678666
  //   0.9^-2.65 = exp(2.65 * 0.1053605) = 1.322079
  //   Ksl = 3 pi mu d eps^-2.65 (Cd Re / 24) = 9.424778e-6 * 1.322079 * 1.678666 = 2.091668e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.01, 0.9)), 2.091668e-5, kRel * 2.091668e-5);
  // eps = 0.9, |u-v| = 2 m/s: Re = 1800 > 1000, Cd = 0.44:
  //   Ksl = pi/8 Cd rho d^2 |u-v| eps^-1.65 = 0.3926991 * 0.44 * 1000 * 1e-6 * 2 * 0.9^-1.65
  //       = 3.455752e-4 * 1.189871 = 4.111899e-4 N s/m
  EXPECT_NEAR(law->ksl(water(2.0, 0.9)), 4.111899e-4, kRel * 4.111899e-4);
}

TEST(DragLawErgunWenYu, IsSchillerNaumannAtEpsOne) {
  const auto law = make_drag_law("ergun_wen_yu");
  const auto sn = make_drag_law("schiller_naumann");
  for (double slip : {0.0, 1e-4, 0.01, 0.5, 2.0})
    EXPECT_NEAR(law->ksl(water(slip, 1.0)), sn->ksl(water(slip, 1.0)), 1e-12 * sn->ksl(water(slip, 1.0)));
}

TEST(DragLawErgunWenYu, DocumentedJumpAtEps08) {
  // Not continuous at eps = 0.8 (docs/drag-laws.md). At zero slip:
  //   Ergun  (eps -> 0.8-): Ksl / (3 pi mu d) = (1/18) 150 (1-eps) / eps = 150 * 0.25 / 18 = 2.083333
  //   Wen-Yu (eps = 0.8):   Ksl / (3 pi mu d) = 0.8^-2.65 = 1.806390
  //   ratio 1.153313
  const auto law = make_drag_law("ergun_wen_yu");
  const double below = law->ksl(water(0.0, 0.8 - 1e-12));
  const double at = law->ksl(water(0.0, 0.8));
  EXPECT_NEAR(below / 9.424778e-6, 2.083333, kRel * 2.083333);
  EXPECT_NEAR(at / 9.424778e-6, 1.806390, kRel * 1.806390);
  EXPECT_NEAR(below / at, 1.153313, kRel * 1.153313);
  // At a superficial Re of 1000 and above the inertial terms differ by ~3.7:
  //   Ergun 1.75 V_p rho |u-v| / d against Wen-Yu pi/8 0.44 rho d^2 |u-v| 0.8^-1.65:
  //   (pi/6 * 1.75) / (pi/8 * 0.44 * 1.445112) = 3.670, plus Ergun's viscous part: 3.733
  const double slip = 1000.0 / 800.0;  // Re = 0.8 * 1000 * 1e-3 * 1.25 / 1e-3 = 1000
  EXPECT_NEAR(law->ksl(water(slip, 0.8 - 1e-12)) / law->ksl(water(slip, 0.8)), 3.73, 0.01);
}

TEST(DragLawErgunWenYu, DenserBedDragsMore) {
  const auto law = make_drag_law("ergun_wen_yu");
  for (double slip : {0.0, 1e-3, 0.1, 1.0}) {
    double previous = 0;
    for (double eps = 1.0; eps > 0.35; eps -= 0.01) {
      const double k = law->ksl(water(slip, eps));
      EXPECT_GT(k, previous) << "eps " << eps << " slip " << slip;
      previous = k;
    }
  }
}

}  // namespace
