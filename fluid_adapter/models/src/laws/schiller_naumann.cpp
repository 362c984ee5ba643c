// Schiller & Naumann (1933), single sphere, no voidage correction:
//   Re = rho d |u - v| / mu                      (slip velocity, eps not used)
//   Cd = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above
//   F  = Cd rho/2 (pi d^2/4) |u - v| (u - v)  =>  Ksl = 3 pi mu d (Cd Re / 24)
// Written with f = Cd Re / 24 so that Ksl is finite at zero slip (Stokes).
#include "pfc/models/drag_law.hpp"

namespace pfc::models {
namespace {

constexpr const char* kName = "schiller_naumann";

class SchillerNaumann final : public DragLaw {
 public:
  std::string_view name() const override { return kName; }

 protected:
  double compute_ksl(const DragInput& in) const override {
    return stokes_ksl(in.mu_f, in.d_p) * schiller_naumann_factor(slip_reynolds(in));
  }
};

}  // namespace

DragLawInfo schiller_naumann_drag_law() {
  return {kName,
          "Schiller & Naumann (1933), single sphere, Re = rho d |u-v| / mu up to ~2e5 (Cd = 0.44 above 1000); "
          "no voidage correction: dilute only",
          [] { return std::make_unique<SchillerNaumann>(); }};
}

}  // namespace pfc::models
