// pfc-stokes-fluid: a TEST participant in the fluid role, for checking the DEM
// adapter (pfc-liggghts) against analytic results. There is no flow solver: the
// fluid is at rest (or moves with a given uniform velocity) and exerts on each
// particle of particle_state
//   Stokes drag   F_d = 3 pi mu d (u_f - v)             (d = 2 radius)
//   buoyancy      F_b = -rho_f V_p g,  V_p = pi d^3 / 6  (upward for g downward)
// explicit coupling: particle_forces = F_d + F_b
// implicit coupling: particle_drag_implicit = (Ksl = 3 pi mu d, u_f), particle_forces = F_b
// Rows come back in the order of the particle_state rows (protocols/fields.md).
// A sphere settling from rest then reaches v_t = (rho_p - rho_f) g d^2 / (18 mu).
//
// It logs the particle count of every window (and the first particle's state), and
// can be told to send a bad value (--bad-value-at-window: NaN, or a huge force)
// to test the DEM side's checks.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "pfc/client/participant.hpp"
#include "pfc/core/user_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pfc-stokes-fluid: test participant (fluid role): Stokes drag and buoyancy in a fluid at rest"};
  double rho = 1000, mu = 1e-3;
  std::vector<double> gravity{0, 0, -9.81}, velocity{0, 0, 0};
  std::string coupling = "explicit";
  std::int64_t bad_at = -1;
  std::string bad_value = "nan";
  int log_every = 1;
  app.add_option("--rho", rho, "fluid density [kg/m^3]");
  app.add_option("--mu", mu, "dynamic viscosity [Pa s]");
  app.add_option("--gravity", gravity, "gravity vector [m/s^2], for buoyancy")->expected(3)->delimiter(',');
  app.add_option("--fluid-velocity", velocity, "uniform fluid velocity u_f [m/s]")->expected(3)->delimiter(',');
  app.add_option("--coupling", coupling, "explicit: send particle_forces; implicit: also particle_drag_implicit")
      ->check(CLI::IsMember({"explicit", "implicit"}));
  app.add_option("--bad-value-at-window", bad_at, "test: send --bad-value as fz of the first particle in window K");
  app.add_option("--bad-value", bad_value, "test: the value sent by --bad-value-at-window (default nan)");
  app.add_option("--log-every", log_every, "log the particle count every K windows (0: never)");
  CLI11_PARSE(app, argc, argv);
  const bool implicit = coupling == "implicit";

  try {
    std::vector<std::string> offers{"particle_forces"};
    if (implicit) offers.push_back("particle_drag_implicit");
    pfc::client::Participant p("fluid", offers, {"particle_state"});
    const std::string& me = p.name();
    std::printf("pfc-stokes-fluid '%s': rho = %g kg/m^3, mu = %g Pa s, g = (%g, %g, %g) m/s^2, %s coupling\n",
                me.c_str(), rho, mu, gravity[0], gravity[1], gravity[2], coupling.c_str());
    std::vector<double> forces, drag;
    pfc::client::Window w;
    while (p.next_window(w)) {
      std::uint64_t n = 0;
      const double* s = nullptr;
      if (p.has("particle_state")) {
        const auto view = p.read("particle_state");
        const auto& h = *view.header;
        if (h.rank != 2 || h.shape[1] != 9 || h.element_type != pfc::protocol::ElementType::f64) {
          p.fail(fmt::format("participant '{}': particle_state at sync point {} is not f64 [N, 9]", me, w.index));
          return 3;
        }
        n = h.shape[0];
        s = view.f64();
      }
      forces.assign(n * 3, 0.0);
      drag.assign(n * 4, 0.0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double* row = s + i * 9;  // tag, x, y, z, vx, vy, vz, radius, density
        const double d = 2 * row[7];
        const double volume = M_PI * d * d * d / 6;
        const double ksl = 3 * M_PI * mu * d;
        for (int c = 0; c < 3; ++c) {
          const double buoyancy = -rho * volume * gravity[c];
          if (implicit) {
            forces[i * 3 + c] = buoyancy;
            drag[i * 4 + 1 + c] = velocity[c];
          } else {
            forces[i * 3 + c] = ksl * (velocity[c] - row[4 + c]) + buoyancy;
          }
        }
        drag[i * 4] = ksl;
      }
      if (static_cast<std::int64_t>(w.index) == bad_at && n > 0) forces[2] = std::stod(bad_value);
      p.write("particle_forces", pfc::protocol::ElementType::f64, {n, 3}, forces.data());
      if (implicit) p.write("particle_drag_implicit", pfc::protocol::ElementType::f64, {n, 4}, drag.data());
      if (log_every > 0 && w.index % log_every == 0) {
        if (n > 0)
          std::printf("pfc-stokes-fluid '%s': window %llu: N = %llu; first: tag %.0f z = %.9g vz = %.9g\n", me.c_str(),
                      static_cast<unsigned long long>(w.index), static_cast<unsigned long long>(n), s[0], s[3], s[6]);
        else
          std::printf("pfc-stokes-fluid '%s': window %llu: N = 0\n", me.c_str(),
                      static_cast<unsigned long long>(w.index));
        std::fflush(stdout);
      }
      p.finish_window();
    }
    return 0;
  } catch (const pfc::UserError& e) {
    std::fprintf(stderr, "pfc-stokes-fluid: %s\n", e.what());
    return 2;
  }
}
