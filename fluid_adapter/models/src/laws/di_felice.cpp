// Di Felice (1994), Int. J. Multiphase Flow 20:153, in the form CFDEMcoupling
// and most CFD-DEM codes use (docs/drag-laws.md checks the powers of eps):
//   Re  = eps rho d |u - v| / mu                  (superficial slip velocity)
//   Cd  = (0.63 + 4.8 / sqrt(Re))^2               (Dallavalle)
//   chi = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)
//   F   = Cd rho/2 (pi d^2/4) eps^2 |u - v| (u - v) eps^-chi
//   =>  Ksl = pi/8 Cd rho d^2 |u - v| eps^(2 - chi)
// With Cd |u - v| = (0.63 sqrt(Re) + 4.8)^2 mu / (eps rho d), Ksl is finite at
// zero slip: Ksl -> pi/8 mu d 4.8^2 eps^(1 - 3.7) = 0.96 * 3 pi mu d eps^-2.7.
#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace pfc::models {
namespace {

constexpr const char* kName = "di_felice";
constexpr double kPi = 3.14159265358979323846;

class DiFelice final : public DragLaw {
 public:
  std::string_view name() const override { return kName; }

 protected:
  double compute_ksl(const DragInput& in) const override {
    const double re = superficial_reynolds(in);
    // log10(Re) -> -inf as Re -> 0: the exponential vanishes and chi -> 3.7.
    const double chi = re > 0.0 ? 3.7 - 0.65 * std::exp(-0.5 * std::pow(1.5 - std::log10(re), 2)) : 3.7;
    const double root = 0.63 * std::sqrt(re) + 4.8;
    return kPi / 8.0 * in.mu_f * in.d_p / in.eps * root * root * std::pow(in.eps, 2.0 - chi);
  }
};

}  // namespace

DragLawInfo di_felice_drag_law() {
  return {kName,
          "Di Felice (1994) voidage function eps^-chi with the Dallavalle Cd; fluidised and sedimenting "
          "suspensions, Re = eps rho d |u-v| / mu about 1e-2 to 1e4",
          [] { return std::make_unique<DiFelice>(); }};
}

}  // namespace pfc::models
