// Beetstra, van der Hoef & Kuipers (2007) drag (laws/beetstra.cpp):
//   F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re / (24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^-(1+4 phi)/2),
//   phi = 1 - eps, Re = eps rho d |u-v| / mu, Ksl = 3 pi mu d eps F.
// Hand computations in the comments; the normalisation checks of
// docs/drag-laws.md (paper eq. 9, Carman-Kozeny, Stokes) are tests here.
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::beta_from_ksl;
using pfc::models::DragInput;
using pfc::models::make_drag_law;
using pfc::models::particle_volume;

constexpr double kRel = 2e-6;
// Water and a 1 mm sphere: 3 pi mu d = 9.424778e-6 N s/m, Re = 1000 eps |u-v|.
DragInput water(double slip, double eps) { return {eps, 1e-3, 1000.0, 1e-3, slip}; }

TEST(DragLawBeetstra, HandComputedValue) {
  const auto law = make_drag_law("beetstra");
  // eps = 0.6 (phi = 0.4), |u-v| = 1/60 m/s: Re = 0.6 * 1000 * 1e-3 / 60 / 1e-3 = 10
  //   10 phi / eps^2             = 4 / 0.36 = 11.11111
  //   eps^2 (1 + 1.5 sqrt(phi))  = 0.36 * (1 + 1.5 * 0.6324555) = 0.36 * 1.948683 = 0.7015260
  //   numerator   1/eps + 3 eps phi + 8.4 Re^-0.343 = 1.666667 + 0.72 + 8.4 * 0.4539416 = 6.199776
  //   denominator 1 + 10^1.2 * 10^-(1 + 1.6)/2 = 1 + 15.84893 * 0.05011872 = 1.794328
  //   prefactor   0.413 Re / (24 eps^2) = 4.13 / 8.64 = 0.4780093
  //   inertial    0.4780093 * 6.199776 / 1.794328 = 1.651621
  //   F = 11.11111 + 0.7015260 + 1.651621 = 13.46426
  //   Ksl = 3 pi mu d eps F = 9.424778e-6 * 0.6 * 13.46426 = 7.613859e-5 N s/m
  EXPECT_NEAR(law->ksl(water(1.0 / 60.0, 0.6)), 7.613859e-5, kRel * 7.613859e-5);
}

TEST(DragLawBeetstra, ZeroSlipLeavesTheViscousPart) {
  const auto law = make_drag_law("beetstra");
  // eps = 0.6, Re = 0: F = 11.11111 + 0.7015260 = 11.81264
  //   Ksl = 9.424778e-6 * 0.6 * 11.81264 = 6.679889e-5 N s/m
  EXPECT_NEAR(law->ksl(water(0.0, 0.6)), 6.679889e-5, kRel * 6.679889e-5);
  // ... approached continuously: the inertial part vanishes like Re^(1.5 + 2 phi)
  EXPECT_NEAR(law->ksl(water(1e-9, 0.6)) / law->ksl(water(0.0, 0.6)), 1.0, 1e-9);
}

TEST(DragLawBeetstra, SingleSphereStokesLimit) {
  // eps = 1, Re -> 0: F = 0 + 1 * (1 + 0) = 1, Ksl = 3 pi mu d.
  const auto law = make_drag_law("beetstra");
  const auto stokes = make_drag_law("stokes");
  EXPECT_DOUBLE_EQ(law->ksl(water(0.0, 1.0)), stokes->ksl(water(0.0, 1.0)));
  // Re = 1e-3: inertial = 0.413e-3 / 24 * (1 + 8.4 * 1e-3^-0.343) / (1 + 1e-3^-0.5) = 1.7e-5 * 90 / 32.6 = 4.8e-5
  EXPECT_NEAR(law->ksl(water(1e-6, 1.0)) / stokes->ksl(water(0.0, 1.0)), 1.0, 1e-4);
}

TEST(DragLawBeetstra, MatchesPaperEquation9WithCorrectedExponent) {
  // He, Bayly & Hassanpour eq. 9: beta = A mu/d^2 phi^2/eps + B mu/d^2 phi/eps Re,
  //   A = 180 + 18 eps^4 (1 + 1.5 sqrt(phi)) / phi,
  //   B = 0.31 (1/eps + 3 eps phi + 8.4 Re^-0.343) / (1 + 10^(3 phi) Re^(2 eps - 2.5)),
  // where the paper prints "Re^(2 eps) - 2.5" and 0.31 is 0.413 * 18 / 24 = 0.30975 rounded.
  // Only the normalisation Ksl = 3 pi mu d eps F (beta = 18 mu eps phi F / d^2) gives this.
  const auto law = make_drag_law("beetstra");
  const double mu = 1e-3, d = 1e-3;
  for (double eps : {0.4, 0.5, 0.6, 0.8, 0.95})
    for (double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
      const double phi = 1 - eps;
      const double a = 180 + 18 * std::pow(eps, 4) * (1 + 1.5 * std::sqrt(phi)) / phi;
      const double b = 0.413 * 18 / 24 * (1 / eps + 3 * eps * phi + 8.4 * std::pow(re, -0.343)) /
                       (1 + std::pow(10.0, 3 * phi) * std::pow(re, 2 * eps - 2.5));
      const double beta_paper = a * mu / (d * d) * phi * phi / eps + b * mu / (d * d) * phi / eps * re;
      const double slip = re / (eps * 1000.0);
      const double beta = beta_from_ksl(law->ksl(water(slip, eps)), eps, d);
      EXPECT_NEAR(beta, beta_paper, 1e-12 * beta_paper) << "eps " << eps << " Re " << re;
    }
}

TEST(DragLawBeetstra, FixedBedIsCarmanKozenyAtLowRe) {
  // A fixed bed (v = 0) with superficial velocity U: model A's fluid momentum
  // 0 = -eps grad p - n Ksl u with n = phi / V_p and u = U / eps gives
  // -dp/dx = phi Ksl U / (V_p eps^2). Beetstra's 10 phi/eps^2 term is Carman-Kozeny,
  // -dp/dx = 180 mu phi^2 U / (eps^3 d^2); its second term adds
  // eps^4 (1 + 1.5 sqrt(phi)) / (10 phi): at eps = 0.4, 0.0256 * 2.161895 / 6 = 0.009224085.
  // (A normalisation without the factor eps would be 1/eps = 2.5 times off.)
  const auto law = make_drag_law("beetstra");
  const double eps = 0.4, phi = 0.6, mu = 1e-3, d = 1e-3, u_superficial = 1e-6;
  const double ksl = law->ksl(water(u_superficial / eps, eps));
  const double dpdx = phi * ksl * u_superficial / (particle_volume(d) * eps * eps);
  const double carman_kozeny = 180 * mu * phi * phi * u_superficial / (std::pow(eps, 3) * d * d);
  EXPECT_NEAR(dpdx / carman_kozeny, 1.009224, 1e-6);
}

TEST(DragLawBeetstra, DenserBedDragsMore) {
  const auto law = make_drag_law("beetstra");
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
