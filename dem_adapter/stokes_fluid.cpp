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
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "pfc/client/participant.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

using pfc::protocol::fields::ParticleDragImplicit;
using pfc::protocol::fields::ParticleForces;
using pfc::protocol::fields::ParticleState;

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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pfc::exit_code::of_command_line(app, e);
  }
  const bool implicit = coupling == "implicit";

  std::unique_ptr<pfc::client::Participant> participant;
  try {
    std::vector<std::string> offers{ParticleForces::name};
    if (implicit) offers.push_back(ParticleDragImplicit::name);
    participant =
        std::make_unique<pfc::client::Participant>("fluid", offers, std::vector<std::string>{ParticleState::name});
    pfc::client::Participant& p = *participant;
    const std::string& me = p.name();
    std::printf("pfc-stokes-fluid '%s': rho = %g kg/m^3, mu = %g Pa s, g = (%g, %g, %g) m/s^2, %s coupling\n",
                me.c_str(), rho, mu, gravity[0], gravity[1], gravity[2], coupling.c_str());
    std::vector<double> forces, drag;
    pfc::client::Window w;
    while (p.next_window(w)) {
      std::uint64_t n = 0;
      const double* s = nullptr;
      if (p.has(ParticleState::name)) {
        const auto view = p.read(ParticleState::name);
        const auto& h = *view.header;
        if (h.rank != 2 || h.shape[1] != ParticleState::width || h.element_type != pfc::protocol::ElementType::f64)
          throw pfc::UserError(fmt::format("participant '{}': particle_state at sync point {} is not f64 [N, {}]", me,
                                           w.index, static_cast<std::size_t>(ParticleState::width)));
        n = h.shape[0];
        s = view.f64();
      }
      forces.assign(n * ParticleForces::width, 0.0);
      drag.assign(n * ParticleDragImplicit::width, 0.0);
      for (std::uint64_t i = 0; i < n; ++i) {
        const double* row = s + i * ParticleState::width;
        double* force = forces.data() + i * ParticleForces::width;
        double* implicit_drag = drag.data() + i * ParticleDragImplicit::width;
        const double d = 2 * row[ParticleState::radius];
        const double volume = M_PI * d * d * d / 6;
        const double ksl = 3 * M_PI * mu * d;
        for (int c = 0; c < 3; ++c) {
          const double buoyancy = -rho * volume * gravity[c];
          if (implicit) {
            force[ParticleForces::fx + c] = buoyancy;
            implicit_drag[ParticleDragImplicit::ufx + c] = velocity[c];
          } else {
            force[ParticleForces::fx + c] = ksl * (velocity[c] - row[ParticleState::vx + c]) + buoyancy;
          }
        }
        implicit_drag[ParticleDragImplicit::ksl] = ksl;
      }
      if (static_cast<std::int64_t>(w.index) == bad_at && n > 0) forces[ParticleForces::fz] = std::stod(bad_value);
      p.write(ParticleForces::name, pfc::protocol::ElementType::f64, {n, ParticleForces::width}, forces.data());
      if (implicit)
        p.write(ParticleDragImplicit::name, pfc::protocol::ElementType::f64, {n, ParticleDragImplicit::width},
                drag.data());
      if (log_every > 0 && w.index % log_every == 0) {
        if (n > 0)
          std::printf("pfc-stokes-fluid '%s': window %llu: N = %llu; first: tag %.0f z = %.9g vz = %.9g\n", me.c_str(),
                      static_cast<unsigned long long>(w.index), static_cast<unsigned long long>(n),
                      s[ParticleState::tag], s[ParticleState::z], s[ParticleState::vz]);
        else
          std::printf("pfc-stokes-fluid '%s': window %llu: N = 0\n", me.c_str(),
                      static_cast<unsigned long long>(w.index));
        std::fflush(stdout);
      }
      p.finish_window();
    }
    return pfc::exit_code::kSuccess;
  } catch (const pfc::client::RunStopped& e) {
    std::fprintf(stderr, "pfc-stokes-fluid: %s\n", e.what());
    return pfc::exit_code::kRunStopped;
  } catch (const std::exception& e) {
    // Its input, or a bug or malformed message (MalformedMessage, already
    // reported: fail() sends once).
    const bool user = dynamic_cast<const pfc::UserError*>(&e) != nullptr;
    std::fprintf(stderr, "pfc-stokes-fluid: %s%s\n", user ? "" : "internal error: ", e.what());
    try {
      if (participant) participant->fail(e.what());
    } catch (const std::exception& again) {
      std::fprintf(stderr, "pfc-stokes-fluid: could not report this to the coupler: %s\n", again.what());
    }
    return user ? pfc::exit_code::kUserError : pfc::exit_code::kInternalError;
  }
}
