// Beetstra, van der Hoef & Kuipers (2007), AIChE J. 53:489, monodisperse
// random arrays of spheres simulated with lattice Boltzmann:
//   phi = 1 - eps, Re = eps rho d |u - v| / mu   (superficial slip velocity)
//   F = 10 phi/eps^2 + eps^2 (1 + 1.5 sqrt(phi))
//     + 0.413 Re / (24 eps^2) (1/eps + 3 eps phi + 8.4 Re^-0.343)
//                             / (1 + 10^(3 phi) Re^-(1 + 4 phi)/2)
//   F_drag = 3 pi mu d eps F (u - v), i.e. Ksl = 3 pi mu d eps F
// F is the drag of one particle normalised by the Stokes drag at the
// superficial velocity, 3 pi mu d eps |u - v|; the drag is the "model A" drag
// (without -V_p grad p). The normalisation and its checks: docs/drag-laws.md.
// In He, Bayly & Hassanpour's eq. 9 form: beta = 18 mu eps phi F / d^2, so
// A = 180 + 18 eps^4 (1 + 1.5 sqrt(phi)) / phi and B = 0.31 (...) with the
// denominator 1 + 10^(3 phi) Re^(2 eps - 2.5) (the paper prints "Re^(2 eps) - 2.5").
#include <cmath>

#include "pfc/models/drag_law.hpp"

namespace pfc::models {
namespace {

constexpr const char* kName = "beetstra";

class Beetstra final : public DragLaw {
 public:
  std::string_view name() const override { return kName; }

 protected:
  double compute_ksl(const DragInput& in) const override {
    const double eps = in.eps;
    const double phi = 1.0 - eps;
    const double re = superficial_reynolds(in);
    double f = 10.0 * phi / (eps * eps) + eps * eps * (1.0 + 1.5 * std::sqrt(phi));
    // The inertial term vanishes as Re -> 0 (like Re^(1.5 + 2 phi)); at Re = 0
    // Re^-0.343 would be inf and 0 * inf NaN, so it is left out there.
    if (re > 0.0) {
      const double numerator = 1.0 / eps + 3.0 * eps * phi + 8.4 * std::pow(re, -0.343);
      const double denominator = 1.0 + std::pow(10.0, 3.0 * phi) * std::pow(re, -0.5 * (1.0 + 4.0 * phi));
      f += 0.413 * re / (24.0 * eps * eps) * numerator / denominator;
    }
    return stokes_ksl(in.mu_f, in.d_p) * eps * f;
  }
};

}  // namespace

DragLawInfo beetstra_drag_law() {
  return {kName,
          "Beetstra, van der Hoef & Kuipers (2007), lattice-Boltzmann fit for monodisperse arrays, "
          "0.1 <= 1 - eps <= 0.6 (sensible down to 0) and Re = eps rho d |u-v| / mu up to 1000",
          [] { return std::make_unique<Beetstra>(); }};
}

}  // namespace pfc::models
