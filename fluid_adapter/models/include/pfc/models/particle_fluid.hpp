#pragma once
// Particle-fluid forces besides the drag law itself (He, Bayly & Hassanpour
// eqs. 7-8) and the single-particle settling solver that tests and benchmarks
// compare against. SI units; docs/drag-laws.md.
#include <array>

#include "pfc/models/drag_law.hpp"

namespace pfc::models {

using Vec3 = std::array<double, 3>;

/// |u_fluid - v_particle| [m/s], the DragInput::slip of a particle.
double slip_speed(const Vec3& u_fluid, const Vec3& v_particle);

/// F_drag = Ksl (u_fluid - v_particle) [N].
Vec3 drag_force(double ksl, const Vec3& u_fluid, const Vec3& v_particle);

/// Pressure-gradient force of paper eq. 7, F_p = -V_p grad p [N], from the
/// gradient of the DYNAMIC (true) pressure p [Pa], so grad_p in [Pa/m].
/// With the hydrostatic part in p (grad p = rho_f g at rest) this force is the
/// buoyancy: count buoyancy once, here or on the DEM side, never both.
Vec3 pressure_gradient_force(double d_p, const Vec3& grad_p);

/// The same from OpenFOAM's incompressible KINEMATIC pressure p/rho_f [m2/s2],
/// grad in [m/s2]: F_p = -V_p rho_f grad(p/rho_f). Forgetting rho_f makes the
/// force rho_f times too small (1000 times in water).
Vec3 pressure_gradient_force_kinematic(double d_p, double rho_f, const Vec3& grad_p_kinematic);

/// A single sphere settling in a quiescent fluid (eps = 1).
struct SettlingInput {
  double d_p = 0.0;    ///< particle diameter [m]
  double rho_p = 0.0;  ///< particle density [kg/m3]
  double rho_f = 0.0;  ///< fluid density [kg/m3]
  double mu_f = 0.0;   ///< fluid DYNAMIC viscosity [Pa s]
  double g = 9.81;     ///< magnitude of gravity [m/s2]
};

struct SettlingResult {
  double velocity = 0.0;  ///< terminal velocity [m/s] along g; negative: the particle rises (rho_p < rho_f)
  double reynolds = 0.0;  ///< rho_f d_p |velocity| / mu_f [-]
  int iterations = 0;     ///< bisection steps taken
};

/// Terminal velocity of one particle at eps = 1 under `law`: solves
/// (rho_p - rho_f) V_p g = Ksl(|v|) |v| for v by bracketing from the Stokes
/// velocity and bisection, to a relative width of `rel_tol`. The law's drag
/// force must grow with the slip (every built-in law does). Invalid input
/// (d_p, rho_f, mu_f not positive; rho_p or g negative; not finite) or a drag
/// force that no velocity balances throws pfc::UserError.
SettlingResult terminal_velocity(const DragLaw& law, const SettlingInput& in, double rel_tol = 1e-12);

}  // namespace pfc::models
