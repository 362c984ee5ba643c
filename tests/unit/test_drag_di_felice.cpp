// Di Felice drag (laws/di_felice.cpp): Cd = (0.63 + 4.8/sqrt(Re))^2,
// chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2), Re = eps rho d |u-v| / mu,
// Ksl = pi/8 Cd rho d^2 |u-v| eps^(2 - chi). Hand computations in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::DragInput;
using pfc::models::make_drag_law;

constexpr double kRel = 2e-6;
constexpr double kPi = 3.14159265358979323846;
// Water and a 1 mm sphere: Re = eps rho d |u-v| / mu = 1000 eps |u-v|.
DragInput water(double slip, double eps = 1.0) { return {eps, 1e-3, 1000.0, 1e-3, slip}; }

TEST(DragLawDiFelice, HandComputedSingleSphere) {
  const auto law = make_drag_law("di_felice");
  // eps = 1, |u-v| = 0.01 m/s: Re = 10
  //   Cd = (0.63 + 4.8 / 3.162278)^2 = (0.63 + 1.517893)^2 = 2.147893^2 = 4.613446
  //   chi = 3.7 - 0.65 exp(-(1.5 - 1)^2 / 2) = 3.7 - 0.65 * 0.8824969 = 3.126377, eps^(2-chi) = 1
  //   Ksl = pi/8 Cd rho d^2 |u-v| = 0.3926991 * 4.613446 * 1000 * 1e-6 * 0.01 = 1.811696e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.01)), 1.811696e-5, kRel * 1.811696e-5);
}

TEST(DragLawDiFelice, HandComputedSuspension) {
  const auto law = make_drag_law("di_felice");
  // eps = 0.5, |u-v| = 0.02 m/s: Re = 0.5 * 1000 * 1e-3 * 0.02 / 1e-3 = 10
  //   Cd = 4.613446, chi = 3.126377 (as above)
  //   eps^(2 - chi) = 0.5^-1.126377 = 2^1.126377 = 2.183098
  //   Ksl = 0.3926991 * 4.613446 * 1000 * 1e-6 * 0.02 * 2.183098 = 7.910220e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.02, 0.5)), 7.910220e-5, kRel * 7.910220e-5);
  // eps = 0.5, |u-v| = 2e-4 m/s: Re = 0.1, log10 Re = -1
  //   Cd = (0.63 + 4.8 / 0.3162278)^2 = (0.63 + 15.17893)^2 = 249.9224
  //   chi = 3.7 - 0.65 exp(-(2.5)^2 / 2) = 3.7 - 0.65 * 0.04393693 = 3.671441
  //   eps^(2 - chi) = 2^1.671441 = 3.185326
  //   Ksl = 0.3926991 * 249.9224 * 1000 * 1e-6 * 2e-4 * 3.185326 = 6.252430e-5 N s/m
  EXPECT_NEAR(law->ksl(water(2e-4, 0.5)), 6.252430e-5, kRel * 6.252430e-5);
}

TEST(DragLawDiFelice, SingleSphereCdAtEpsOne) {
  // At eps = 1 the voidage function is 1 and the law is the Dallavalle single-sphere Cd.
  const auto law = make_drag_law("di_felice");
  for (double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
    const DragInput in = water(re / 1000.0);
    const double cd = law->ksl(in) / (kPi / 8 * in.rho_f * in.d_p * in.d_p * in.slip);
    const double expected = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
    EXPECT_NEAR(cd, expected, 1e-12 * expected) << "Re " << re;
  }
}

TEST(DragLawDiFelice, VoidageExponent) {
  // At a fixed superficial Re, Ksl(eps) / Ksl(1) = eps^(1 - chi): Ksl = pi/8 mu d / eps
  // (0.63 sqrt(Re) + 4.8)^2 eps^(2 - chi).
  const auto law = make_drag_law("di_felice");
  auto ratio = [&](double re) { return law->ksl(water(2 * re / 1000.0, 0.5)) / law->ksl(water(re / 1000.0)); };
  // Re = 10^1.5 = 31.62: chi at its minimum 3.7 - 0.65 = 3.05, 0.5^(1 - 3.05) = 2^2.05 = 4.141060
  EXPECT_NEAR(ratio(std::pow(10.0, 1.5)), 4.141060, kRel * 4.141060);
  // Re = 1e6: (1.5 - 6)^2 / 2 = 10.125, chi = 3.7 - 0.65 * 4.0e-5 = 3.699974, 2^2.699974 = 6.497902
  EXPECT_NEAR(ratio(1e6), 6.497902, kRel * 6.497902);
}

TEST(DragLawDiFelice, ZeroSlipLimit) {
  // Re -> 0: Cd |u-v| -> 4.8^2 mu / (eps rho d), chi -> 3.7:
  //   Ksl -> pi/8 mu d 23.04 eps^(1 - 3.7) = 0.96 * 3 pi mu d eps^-2.7
  // eps = 1: 0.96 * 9.424778e-6 = 9.047787e-6; eps = 0.5: * 2^2.7 = 6.498019 -> 5.879269e-5
  const auto law = make_drag_law("di_felice");
  EXPECT_NEAR(law->ksl(water(0.0)), 9.047787e-6, kRel * 9.047787e-6);
  EXPECT_NEAR(law->ksl(water(0.0, 0.5)), 5.879269e-5, kRel * 5.879269e-5);
  // and the limit is approached continuously
  EXPECT_NEAR(law->ksl(water(1e-12, 0.5)) / law->ksl(water(0.0, 0.5)), 1.0, 1e-3);
}

TEST(DragLawDiFelice, DenserSuspensionDragsMore) {
  const auto law = make_drag_law("di_felice");
  for (double slip : {1e-5, 1e-3, 0.1, 1.0}) {
    double previous = 0;
    for (double eps = 1.0; eps > 0.35; eps -= 0.01) {
      const double k = law->ksl(water(slip, eps));
      EXPECT_GT(k, previous) << "eps " << eps << " slip " << slip;
      previous = k;
    }
  }
}

}  // namespace
