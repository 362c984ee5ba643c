#include "pfc/models/drag_law.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "pfc/core/user_error.hpp"

namespace pfc::models {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string str(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

[[noreturn]] void bad_input(std::string_view law, const char* quantity, double value, const char* range,
                            const char* hint) {
  std::ostringstream os;
  os << "drag law '" << law << "': " << quantity << " = " << str(value) << " is outside " << range << "; " << hint
     << " (docs/drag-laws.md)";
  throw UserError(os.str());
}

}  // namespace

double DragLaw::ksl(const DragInput& in) const {
  if (!(in.eps > 0.0 && in.eps <= 1.0))
    bad_input(name(), "fluid volume fraction eps", in.eps, "(0, 1]",
              "the void fraction at a particle must be positive: clip it to 1 - solidFractionMax in the fluid "
              "adapter or use cells larger than the particles");
  if (!(in.d_p > 0.0 && std::isfinite(in.d_p)))
    bad_input(name(), "particle diameter d_p [m]", in.d_p, "(0, inf)", "check the particle radius sent by the DEM");
  if (!(in.rho_f > 0.0 && std::isfinite(in.rho_f)))
    bad_input(name(), "fluid density rho_f [kg/m3]", in.rho_f, "(0, inf)", "check the fluid's transport properties");
  if (!(in.mu_f > 0.0 && std::isfinite(in.mu_f)))
    bad_input(name(), "fluid dynamic viscosity mu_f [Pa s]", in.mu_f, "(0, inf)",
              "pass mu = rho * nu when the solver gives the kinematic nu");
  if (!(in.slip >= 0.0 && std::isfinite(in.slip)))
    bad_input(name(), "slip speed |u - v| [m/s]", in.slip, "[0, inf)",
              "a non-finite fluid or particle velocity came in: the run has diverged upstream");
  return compute_ksl(in);
}

double particle_volume(double d_p) { return kPi / 6.0 * d_p * d_p * d_p; }

double stokes_ksl(double mu_f, double d_p) { return 3.0 * kPi * mu_f * d_p; }

double slip_reynolds(const DragInput& in) { return in.rho_f * in.d_p * in.slip / in.mu_f; }

double superficial_reynolds(const DragInput& in) { return in.eps * slip_reynolds(in); }

double schiller_naumann_factor(double re) {
  if (re < 1000.0) return 1.0 + 0.15 * std::pow(re, 0.687);
  return 0.44 * re / 24.0;
}

double beta_from_ksl(double ksl, double eps, double d_p) { return ksl * (1.0 - eps) / particle_volume(d_p); }

double ksl_from_beta(double beta, double eps, double d_p) {
  if (!(eps < 1.0))
    throw UserError("ksl_from_beta: eps = " + str(eps) +
                    " must be < 1: at eps = 1 beta = Ksl (1 - eps) / V_p is 0 whatever Ksl is; use the drag law's "
                    "Ksl directly");
  return beta * particle_volume(d_p) / (1.0 - eps);
}

}  // namespace pfc::models
