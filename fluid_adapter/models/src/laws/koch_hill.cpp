// Hill, Koch & Ladd (2001), J. Fluid Mech. 448:213 and 448:243, in the form
// Benyahia, Syamlal & O'Brien (2006), Powder Technol. 162:166 extended to all
// solid fractions and Reynolds numbers (the form MFiX calls KOCH_HILL):
//   phi = 1 - eps, Re = eps rho d |u - v| / (2 mu)   (superficial, on the RADIUS)
//   w   = exp(-10 (0.4 - phi) / phi)
//   F0  = (1-w) (1 + 3 sqrt(phi/2) + 135/64 phi ln phi + 17.14 phi)
//              / (1 + 0.681 phi - 8.48 phi^2 + 8.16 phi^3) + w 10 phi / eps^3   (0.01 < phi < 0.4)
//       = 10 phi / eps^3                                                        (phi >= 0.4)
//   F1  = sqrt(2/phi) / 40 (0.01 < phi <= 0.1);  0.11 + 0.00051 exp(11.6 phi) (phi > 0.1)
//   F2  = (1-w) (1 + 3 sqrt(phi/2) + 135/64 phi ln phi + 17.89 phi)
//              / (1 + 0.681 phi - 11.03 phi^2 + 15.41 phi^3) + w 10 phi / eps^3 (phi < 0.4)
//       = 10 phi / eps^3                                                        (phi >= 0.4)
//   F3  = 0.9351 phi + 0.03667 (phi < 0.0953);  0.0673 + 0.212 phi + 0.0232 / eps^5 (phi >= 0.0953)
//   phi <= 0.01: F = 1 + 3/8 Re       for Re <= Re_t1 = (F2 - 1) / (3/8 - F3), else F2 + F3 Re
//   phi >  0.01: F = F0 + F1 Re^2     for Re <= Re_t2 = (F3 + sqrt(F3^2 - 4 F1 (F0 - F2))) / (2 F1),
//                                     else F2 + F3 Re
//   beta = 18 mu eps^2 phi F / d^2   =>   Ksl = 3 pi mu d eps^2 F
// F is normalised by the Stokes drag at the superficial velocity and counts the
// TOTAL fluid force of the arrays (drag plus the mean pressure gradient's share),
// hence eps^2 here against Beetstra's eps (F_HKL = F_Beetstra / eps).
// At Re = 0 this gives the Re -> 0 limit (MFiX returns 0 there, which is the
// right force but the wrong Ksl for implicit drag).
#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace pfc::models {
namespace {

constexpr const char* kName = "koch_hill";

double koch_hill_f(double phi, double re) {
  const double eps = 1.0 - phi;
  const double dense = 10.0 * phi / (eps * eps * eps);
  // phi ln phi -> 0 and w -> 0 as phi -> 0; at phi = 0 both would be NaN.
  const double phi_ln_phi = phi > 0.0 ? phi * std::log(phi) : 0.0;
  const double w = phi > 0.0 ? std::exp(-10.0 * (0.4 - phi) / phi) : 0.0;
  const double common = 1.0 + 3.0 * std::sqrt(0.5 * phi) + 135.0 / 64.0 * phi_ln_phi;
  const double f2 = phi < 0.4 ? (1.0 - w) * (common + 17.89 * phi) /
                                        (1.0 + 0.681 * phi - 11.03 * phi * phi + 15.41 * phi * phi * phi) +
                                    w * dense
                              : dense;
  const double f3 = phi < 0.0953 ? 0.9351 * phi + 0.03667 : 0.0673 + 0.212 * phi + 0.0232 / std::pow(eps, 5);
  if (phi <= 0.01) {
    const double re_t1 = (f2 - 1.0) / (3.0 / 8.0 - f3);
    return re <= re_t1 ? 1.0 + 3.0 / 8.0 * re : f2 + f3 * re;
  }
  const double f0 =
      phi < 0.4 ? (1.0 - w) * (common + 17.14 * phi) / (1.0 + 0.681 * phi - 8.48 * phi * phi + 8.16 * phi * phi * phi) +
                      w * dense
                : dense;
  const double f1 = phi <= 0.1 ? std::sqrt(2.0 / phi) / 40.0 : 0.11 + 0.00051 * std::exp(11.6 * phi);
  // The discriminant is positive for 0.01 < phi < 0.99 (smallest 0.0138, near
  // phi = 0.011; checked numerically); clamped at 0 so that round-off can never give NaN.
  const double discriminant = std::fmax(f3 * f3 - 4.0 * f1 * (f0 - f2), 0.0);
  const double re_t2 = (f3 + std::sqrt(discriminant)) / (2.0 * f1);
  return re <= re_t2 ? f0 + f1 * re * re : f2 + f3 * re;
}

class KochHill final : public DragLaw {
 public:
  std::string_view name() const override { return kName; }

 protected:
  double compute_ksl(const DragInput& in) const override {
    const double re_radius = 0.5 * superficial_reynolds(in);
    return stokes_ksl(in.mu_f, in.d_p) * in.eps * in.eps * koch_hill_f(1.0 - in.eps, re_radius);
  }
};

}  // namespace

DragLawInfo koch_hill_drag_law() {
  return {kName,
          "Hill, Koch & Ladd (2001) lattice-Boltzmann fits, extended to all eps and Re by Benyahia, Syamlal & "
          "O'Brien (2006); data for 1 - eps up to ~0.6 and moderate Re (order 100)",
          [] { return std::make_unique<KochHill>(); }};
}

}  // namespace pfc::models
