// Koch-Hill drag (laws/koch_hill.cpp): Hill, Koch & Ladd (2001) as extended by
// Benyahia, Syamlal & O'Brien (2006); Re = eps rho d |u-v| / (2 mu) on the
// particle RADIUS, Ksl = 3 pi mu d eps^2 F. Hand computations in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::DragInput;
using pfc::models::make_drag_law;
using pfc::models::particle_volume;

constexpr double kRel = 2e-6;
// Water and a 1 mm sphere: 3 pi mu d = 9.424778e-6 N s/m, Re = eps rho d |u-v| / (2 mu) = 500 eps |u-v|.
DragInput water(double slip, double eps) { return {eps, 1e-3, 1000.0, 1e-3, slip}; }

// phi = 0.4 (eps = 0.6), where F0 = F2 = 10 phi / eps^3 = 4 / 0.216 = 18.51852,
//   F1 = 0.11 + 0.00051 exp(11.6 * 0.4) = 0.11 + 0.00051 * 103.5443 = 0.1628076,
//   F3 = 0.0673 + 0.212 * 0.4 + 0.0232 / 0.6^5 = 0.1521 + 0.0232 / 0.07776 = 0.4504539,
//   Re_t2 = (F3 + sqrt(F3^2 - 0)) / (2 F1) = F3 / F1 = 2.766786.
TEST(DragLawKochHill, HandComputedBelowTransition) {
  const auto law = make_drag_law("koch_hill");
  // |u-v| = 0.005 m/s: Re = 0.6 * 1000 * 1e-3 * 0.005 / 2e-3 = 1.5 < Re_t2
  //   F = F0 + F1 Re^2 = 18.51852 + 0.1628076 * 2.25 = 18.88484
  //   Ksl = 3 pi mu d eps^2 F = 9.424778e-6 * 0.36 * 18.88484 = 6.407474e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.005, 0.6)), 6.407474e-5, kRel * 6.407474e-5);
}

TEST(DragLawKochHill, HandComputedAboveTransition) {
  const auto law = make_drag_law("koch_hill");
  // |u-v| = 0.1 m/s: Re = 30 > Re_t2
  //   F = F2 + F3 Re = 18.51852 + 0.4504539 * 30 = 32.03214
  //   Ksl = 9.424778e-6 * 0.36 * 32.03214 = 1.086825e-4 N s/m
  EXPECT_NEAR(law->ksl(water(0.1, 0.6)), 1.086825e-4, kRel * 1.086825e-4);
}

TEST(DragLawKochHill, HandComputedDilute) {
  const auto law = make_drag_law("koch_hill");
  // eps = 1 (phi = 0): F2 = 1, F3 = 0.03667, Re_t1 = (F2 - 1) / (3/8 - F3) = 0, so for Re > 0
  // F = F2 + F3 Re. |u-v| = 0.02 m/s: Re = 1000 * 1e-3 * 0.02 / 2e-3 = 10
  //   F = 1 + 0.3667 = 1.3667, Ksl = 9.424778e-6 * 1.3667 = 1.288084e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.02, 1.0)), 1.288084e-5, kRel * 1.288084e-5);
  // phi = 0.005 (eps = 0.995), Oseen branch:
  //   F2 = (1 + 3 sqrt(0.0025) + 135/64 * 0.005 ln 0.005 + 17.89 * 0.005)
  //        / (1 + 0.681 * 0.005 - 11.03 * 0.005^2 + 15.41 * 0.005^3)
  //      = (1 + 0.15 - 0.05588 + 0.08945) / 1.003131 = 1.183569 / 1.003131 = 1.179875
  //   F3 = 0.9351 * 0.005 + 0.03667 = 0.04134550, Re_t1 = 0.179875 / 0.3336545 = 0.5391053
  //   Re = 0.3 < Re_t1: F = 1 + 3/8 * 0.3 = 1.1125
  //   Ksl = 9.424778e-6 * 0.995^2 * 1.1125 = 9.424778e-6 * 0.990025 * 1.1125 = 1.038048e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.3 / (500 * 0.995), 0.995)), 1.038048e-5, kRel * 1.038048e-5);
}

TEST(DragLawKochHill, ZeroSlipLimits) {
  const auto law = make_drag_law("koch_hill");
  const auto stokes = make_drag_law("stokes");
  // eps = 1: F = 1, Stokes.
  EXPECT_DOUBLE_EQ(law->ksl(water(0.0, 1.0)), stokes->ksl(water(0.0, 1.0)));
  // eps = 0.6: F = F0 = 18.51852, Ksl = 9.424778e-6 * 0.36 * 18.51852 = 6.283185e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.0, 0.6)), 6.283185e-5, kRel * 6.283185e-5);
}

TEST(DragLawKochHill, DenseFixedBedIsCarmanKozeny) {
  // For phi >= 0.4 at Re -> 0, F = 10 phi / eps^3: with -dp/dx = phi Ksl U / (V_p eps^2)
  // (see DragLawBeetstra.FixedBedIsCarmanKozenyAtLowRe) this is Carman-Kozeny exactly,
  // 180 mu phi^2 U / (eps^3 d^2), which pins the eps^2 of Ksl = 3 pi mu d eps^2 F.
  const auto law = make_drag_law("koch_hill");
  for (double eps : {0.6, 0.5, 0.4}) {
    const double phi = 1 - eps, mu = 1e-3, d = 1e-3, u_superficial = 1e-9;
    const double ksl = law->ksl(water(u_superficial / eps, eps));
    const double dpdx = phi * ksl * u_superficial / (particle_volume(d) * eps * eps);
    const double carman_kozeny = 180 * mu * phi * phi * u_superficial / (std::pow(eps, 3) * d * d);
    EXPECT_NEAR(dpdx / carman_kozeny, 1.0, 1e-9) << "eps " << eps;
  }
}

TEST(DragLawKochHill, ContinuousAtTheTransitionReynoldsNumber) {
  // Re_t2 is where F0 + F1 Re^2 = F2 + F3 Re; scan each phi finely in Re and
  // require no step larger than the smooth growth over the step.
  const auto law = make_drag_law("koch_hill");
  for (double phi : {0.02, 0.05, 0.0953, 0.1, 0.2, 0.3, 0.35, 0.39, 0.4, 0.5, 0.6, 0.64}) {
    const double eps = 1 - phi;
    double previous = law->ksl(water(0.0, eps));
    for (double re = 0.05; re < 20; re += 0.05) {
      const double k = law->ksl(water(re / (500 * eps), eps));
      EXPECT_LT(std::fabs(k / previous - 1), 0.02) << "phi " << phi << " Re " << re;
      previous = k;
    }
  }
}

TEST(DragLawKochHill, DenserBedDragsMoreAboveOnePercentSolids) {
  // The correlation is piecewise in phi: F jumps up from 1 + 3/8 Re to about
  // F0 = 1.27 at phi = 0.01, and below that eps^2 makes Ksl fall slightly
  // with phi; at slip Re above ~2000, eps^3 F3 falls with phi for phi 0.12-0.25.
  // docs/drag-laws.md. Between those: monotone.
  const auto law = make_drag_law("koch_hill");
  for (double slip : {0.0, 1e-3, 0.1, 1.0}) {
    double previous = 0;
    for (double eps = 0.985; eps > 0.35; eps -= 0.01) {
      const double k = law->ksl(water(slip, eps));
      EXPECT_GT(k, previous) << "eps " << eps << " slip " << slip;
      previous = k;
    }
  }
  EXPECT_GT(law->ksl(water(0.0, 0.9899)) / law->ksl(water(0.0, 0.9901)), 1.25);
}

}  // namespace
