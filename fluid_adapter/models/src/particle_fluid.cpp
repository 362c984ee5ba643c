#include "pfc/models/particle_fluid.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "pfc/core/user_error.hpp"

namespace pfc::models {
namespace {

std::string str(double v) {
  std::ostringstream os;
  os << std::setprecision(10) << v;
  return os.str();
}

void require(bool ok, const char* quantity, double value, const char* range) {
  if (!ok) throw UserError(std::string("terminal_velocity: ") + quantity + " = " + str(value) + " is outside " + range);
}

}  // namespace

double slip_speed(const Vec3& u_fluid, const Vec3& v_particle) {
  return std::hypot(u_fluid[0] - v_particle[0], u_fluid[1] - v_particle[1], u_fluid[2] - v_particle[2]);
}

Vec3 drag_force(double ksl, const Vec3& u_fluid, const Vec3& v_particle) {
  return {ksl * (u_fluid[0] - v_particle[0]), ksl * (u_fluid[1] - v_particle[1]), ksl * (u_fluid[2] - v_particle[2])};
}

Vec3 pressure_gradient_force(double d_p, const Vec3& grad_p) {
  const double v = particle_volume(d_p);
  return {-v * grad_p[0], -v * grad_p[1], -v * grad_p[2]};
}

Vec3 pressure_gradient_force_kinematic(double d_p, double rho_f, const Vec3& grad_p_kinematic) {
  return pressure_gradient_force(
      d_p, {rho_f * grad_p_kinematic[0], rho_f * grad_p_kinematic[1], rho_f * grad_p_kinematic[2]});
}

SettlingResult terminal_velocity(const DragLaw& law, const SettlingInput& in, double rel_tol) {
  require(in.d_p > 0.0 && std::isfinite(in.d_p), "particle diameter d_p [m]", in.d_p, "(0, inf)");
  require(in.rho_p >= 0.0 && std::isfinite(in.rho_p), "particle density rho_p [kg/m3]", in.rho_p, "[0, inf)");
  require(in.rho_f > 0.0 && std::isfinite(in.rho_f), "fluid density rho_f [kg/m3]", in.rho_f, "(0, inf)");
  require(in.mu_f > 0.0 && std::isfinite(in.mu_f), "fluid dynamic viscosity mu_f [Pa s]", in.mu_f, "(0, inf)");
  require(in.g >= 0.0 && std::isfinite(in.g), "gravity g [m/s2]", in.g, "[0, inf)");
  require(rel_tol > 0.0 && rel_tol < 1.0, "rel_tol", rel_tol, "(0, 1)");

  // Net weight minus buoyancy; a light particle rises at the speed a heavy one
  // of the same |rho_p - rho_f| sinks.
  const double net_weight = (in.rho_p - in.rho_f) * particle_volume(in.d_p) * in.g;
  const double target = std::fabs(net_weight);
  SettlingResult result;
  if (target == 0.0) return result;

  DragInput drag{1.0, in.d_p, in.rho_f, in.mu_f, 0.0};
  auto residual = [&](double v) {  // drag force minus net weight, < 0 below the terminal velocity
    drag.slip = v;
    return law.ksl(drag) * v - target;
  };
  double lo = 0.0;
  double hi = target / stokes_ksl(in.mu_f, in.d_p);  // the Stokes velocity
  for (int k = 0; residual(hi) < 0.0; ++k) {
    if (k == 200)
      throw UserError("terminal_velocity: the drag of law '" + std::string(law.name()) +
                      "' does not balance the net weight " + str(target) + " N at any slip up to " + str(hi) + " m/s");
    lo = hi;
    hi *= 2.0;
  }
  while (hi - lo > rel_tol * hi && result.iterations < 400) {
    const double mid = 0.5 * (lo + hi);
    (residual(mid) < 0.0 ? lo : hi) = mid;
    ++result.iterations;
  }
  const double v = 0.5 * (lo + hi);
  result.velocity = net_weight > 0.0 ? v : -v;
  result.reynolds = in.rho_f * in.d_p * v / in.mu_f;
  return result;
}

}  // namespace pfc::models
