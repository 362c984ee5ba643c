// Ergun (1952) for dense, Wen & Yu (1966) for dilute, switched at eps = 0.8 as
// Gidaspow (1994) does; He, Bayly & Hassanpour eq. 10 (its "1..75" is 1.75):
//   eps <  0.8: beta = 150 mu (1-eps)^2 / (eps d^2) + 1.75 (1-eps) rho |u-v| / d
//   eps >= 0.8: beta = 3/4 Cd eps (1-eps) rho |u-v| / d * eps^-2.65,
//               Cd = 24/Re (1 + 0.15 Re^0.687) (Re < 1000), 0.44 above,
//               Re = eps rho d |u - v| / mu
// and Ksl = beta V_p / (1 - eps) (eq. 8), which stays finite at eps = 1:
//   Ergun:   Ksl = V_p (150 mu (1-eps) / (eps d^2) + 1.75 rho |u-v| / d)
//   Wen-Yu:  Ksl = 3 pi mu d eps^-2.65 (Cd Re / 24)
// The two branches do not meet at eps = 0.8 (Ergun is 1.15 times Wen-Yu at
// Re -> 0, 1.06 at Re = 1-10, 3.7 at Re >= 1000); docs/drag-laws.md.
#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace pfc::models {
namespace {

constexpr const char* kName = "ergun_wen_yu";
constexpr double kSwitchEps = 0.8;

class ErgunWenYu final : public DragLaw {
 public:
  std::string_view name() const override { return kName; }

 protected:
  double compute_ksl(const DragInput& in) const override {
    if (in.eps < kSwitchEps) {
      const double viscous = 150.0 * in.mu_f * (1.0 - in.eps) / (in.eps * in.d_p * in.d_p);
      const double inertial = 1.75 * in.rho_f * in.slip / in.d_p;
      return particle_volume(in.d_p) * (viscous + inertial);
    }
    return stokes_ksl(in.mu_f, in.d_p) * std::pow(in.eps, -2.65) * schiller_naumann_factor(superficial_reynolds(in));
  }
};

}  // namespace

DragLawInfo ergun_wen_yu_drag_law() {
  return {kName,
          "Gidaspow (1994): Ergun (1952) packed-bed law for eps < 0.8, Wen & Yu (1966) above; discontinuous "
          "at eps = 0.8",
          [] { return std::make_unique<ErgunWenYu>(); }};
}

}  // namespace pfc::models
