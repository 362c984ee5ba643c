#pragma once
// Drag laws of unresolved CFD-DEM: the fluid-particle drag on ONE particle, as a
// coefficient Ksl so that F_drag = Ksl (u_fluid - v_particle). Plain C++, no
// OpenFOAM, shared by the fluid adapter and the tests. Formulas, sources,
// validity and how to add a law: docs/drag-laws.md.
//
// Units: SI throughout. The viscosity is the DYNAMIC viscosity mu [Pa s];
// OpenFOAM's incompressible solvers carry the kinematic nu = mu / rho [m2/s],
// so pass mu_f = rho_f * nu.
//
// The drag here is the "model A" drag of He, Bayly & Hassanpour eq. 7: the
// pressure-gradient force -V_p grad p (particle_fluid.hpp) is a separate term,
// so no law includes buoyancy or the part of the drag that the mean pressure
// gradient already carries.
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace pfc::models {

/// What a drag law needs to know about one particle and the fluid around it.
struct DragInput {
  double eps = 1.0;    ///< fluid volume fraction (void fraction) at the particle [-], 0 < eps <= 1
  double d_p = 0.0;    ///< particle diameter [m]
  double rho_f = 0.0;  ///< fluid density [kg/m3]
  double mu_f = 0.0;   ///< fluid DYNAMIC viscosity [Pa s] (= rho_f * nu for OpenFOAM's kinematic nu)
  double slip = 0.0;   ///< slip speed |u_fluid - v_particle| [m/s], u the interstitial fluid velocity
};

/// A drag law. Implementations are stateless and const: one object may serve
/// every particle, from several threads.
class DragLaw {
 public:
  virtual ~DragLaw() = default;

  /// The name the registry knows the law by ("beetstra"), as written in a case file.
  virtual std::string_view name() const = 0;

  /// The drag coefficient Ksl [N s/m = kg/s] of one particle, F_drag = Ksl (u - v).
  /// Checks the input first: a value outside its range (eps not in (0, 1],
  /// d_p, rho_f or mu_f not positive, slip negative, anything not finite)
  /// throws pfc::UserError naming the law, the quantity and its value.
  /// Ksl stays finite at slip = 0 (its zero-slip limit), as implicit drag needs.
  double ksl(const DragInput& in) const;

 protected:
  /// The law for an input that ksl() has checked. Returns a finite Ksl > 0.
  virtual double compute_ksl(const DragInput& in) const = 0;
};

// ---- Registry: drag laws chosen by name at run time ------------------------

/// One registered drag law.
struct DragLawInfo {
  std::string name;     ///< lower_snake_case, as in a case file
  std::string summary;  ///< one line: source, validity
  std::function<std::unique_ptr<DragLaw>()> make;
};

/// A new drag law by name; an unknown name throws pfc::UserError listing the known ones.
std::unique_ptr<DragLaw> make_drag_law(const std::string& name);

/// The registered names, in registration order (built-in laws first).
std::vector<std::string> drag_law_names();

/// Every registered law with its summary, in registration order.
const std::vector<DragLawInfo>& drag_laws();

/// Adds a law at run time (a plugin or a test). Built-in laws are listed in
/// drag_law_registry.cpp instead. An empty or taken name, or no factory, throws
/// pfc::UserError. Not thread-safe: register at start-up.
void register_drag_law(DragLawInfo info);

// ---- Helpers shared by the laws, the adapter and the tests -----------------

/// Particle volume pi d^3 / 6 [m3].
double particle_volume(double d_p);

/// Stokes drag coefficient of a single sphere, 3 pi mu d [N s/m].
double stokes_ksl(double mu_f, double d_p);

/// Particle Reynolds number of the slip velocity, rho_f d_p |u - v| / mu_f [-].
double slip_reynolds(const DragInput& in);

/// Particle Reynolds number of the superficial slip velocity,
/// eps rho_f d_p |u - v| / mu_f [-] (the Re_p of the paper, of Di Felice, Beetstra, Wen & Yu).
double superficial_reynolds(const DragInput& in);

/// Schiller & Naumann's single-sphere drag factor f = Cd Re / 24:
/// 1 + 0.15 Re^0.687 for Re < 1000, 0.44 Re / 24 above. f -> 1 (Stokes) as Re -> 0.
double schiller_naumann_factor(double re);

/// The interphase momentum exchange coefficient beta [kg/(m3 s)] of paper eq. 8,
/// F_d = beta V_p / (1 - eps) (u - v): beta = Ksl (1 - eps) / V_p. Zero at eps = 1.
double beta_from_ksl(double ksl, double eps, double d_p);

/// The inverse, Ksl = beta V_p / (1 - eps). Needs eps < 1 (at eps = 1 beta is 0
/// for every Ksl): eps >= 1 throws pfc::UserError.
double ksl_from_beta(double beta, double eps, double d_p);

}  // namespace pfc::models
