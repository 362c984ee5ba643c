// One sphere settling in water with the real solvers (cases/settling_sphere_water):
// pfcFluidFoam (OpenFOAM) and pfc-liggghts (LIGGGHTS) through `pfc run`. The fluid's
// density is a third of the particle's, so the buoyancy (carried by the fluid's
// pressure-gradient force, docs/fluid-adapter.md) is half the size of the net weight:
// without it the sphere settles 50% faster, with it counted twice 50% slower. The
// reference is the root of Stokes' law's force balance with the buoyancy,
//     m dv/dt = (m - m_f) g - 3 pi mu d v   ->   v_t = (rho_p - rho_f) g d^2 / (18 mu),
// met within 1% (the fluid the sphere drags along in its 5 mm cell biases the slip
// velocity by d / (2 h) = 1% at most once the flow is steady, far less in 0.1 s).
//  - explicit coupling, 1 ms windows (0.6 relaxation times), case.yaml;
//  - implicit coupling, 10 ms windows (6 relaxation times, where explicit coupling
//    is unstable), case_implicit.yaml: LIGGGHTS applies Ksl (uf - v) at every DEM step.
// About 15-30 s each here.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include "solver_test_support.hpp"

namespace fs = std::filesystem;
using pfc::test::read_file;

namespace {

double value_in(const std::string& text, const std::string& pattern, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) {
    ADD_FAILURE() << what << ": " << pattern << " not found";
    return NAN;
  }
  return std::stod(m[1].str());
}

struct Physics {
  double d, rho_p, rho_f, mu;
  double g = 9.81;
  double terminal_velocity() const { return (rho_p - rho_f) * g * d * d / (18 * mu); }
  double relaxation_time() const { return rho_p * d * d / (18 * mu); }
};

// The particle and the fluid as the case defines them.
Physics physics_of(const fs::path& dir, const std::string& fluid) {
  const std::string dem = read_file(dir / "dem" / "in.liggghts");
  const std::string transport = read_file(dir / fluid / "constant" / "transportProperties");
  Physics p{};
  p.d = value_in(dem, R"(set\s+atom 1 diameter (\S+) density)", "dem/in.liggghts");
  p.rho_p = value_in(dem, R"(set\s+atom 1 diameter \S+ density (\S+))", "dem/in.liggghts");
  p.rho_f = value_in(transport, R"(\brho\s+([-+.eE0-9]+);)", "transportProperties");
  p.mu = p.rho_f * value_in(transport, R"(\bnu\s+([-+.eE0-9]+);)", "transportProperties");
  return p;
}

struct Settled {
  double v_end = NAN;     // settling speed at the end [m/s]
  double v_before = NAN;  // 10 ms (6 relaxation times) earlier
  double t_end = NAN;
  double newton_error = NAN;
  double seconds = 0;
};

// Runs `case_file` of the copied case and reads the sphere's velocity and the monitors.
Settled run_case(const fs::path& dir, const std::string& case_file, const std::string& fluid, const std::string& tag) {
  Settled s;
  const auto t0 = std::chrono::steady_clock::now();
  const auto run = pfc::test::run_pfc(dir / case_file);
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(run.exit_code, 0) << run.output;
  if (run.exit_code != 0) return s;
  const std::string case_text = read_file(dir / case_file);
  const double window = value_in(case_text, R"(window:\s*([-+.eE0-9]+))", case_file);
  const double end = value_in(case_text, R"(\bend:\s*([-+.eE0-9]+))", case_file);

  const auto velocity = pfc::test::read_print_file(dir / "dem" / ("particle_velocity" + tag + ".txt"));
  const auto t = velocity.column("t"), vy = velocity.column("vy");
  EXPECT_NEAR(t.empty() ? 0 : t.back(), end, 1e-9) << "particle_velocity" << tag << ".txt ends early";
  if (t.empty()) return s;
  s.t_end = t.back();
  s.v_end = -vy.back();
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] <= t.back() - 0.01 + 1e-9) s.v_before = -vy[i];

  // Every window: the one sphere inside the mesh; the drag sent equals the momentum taken.
  const auto monitors = pfc::test::read_csv(dir / fluid / "postProcessing" / "pfc" / "monitors.csv");
  EXPECT_EQ(monitors.rows.size(), static_cast<std::size_t>(std::llround(end / window))) << "one row per window";
  const auto particles = monitors.column("particles"), outside = monitors.column("outside");
  EXPECT_TRUE(std::all_of(particles.begin(), particles.end(), [](double n) { return n == 1; }))
      << "the sphere was lost in a window";
  EXPECT_TRUE(std::all_of(outside.begin(), outside.end(), [](double n) { return n == 0; }));
  const auto newton = monitors.column("newton_relative_error");
  if (!newton.empty()) s.newton_error = *std::max_element(newton.begin(), newton.end());
  return s;
}

void expect_terminal(const Settled& s, const Physics& p, const char* what) {
  const double v_t = p.terminal_velocity();
  EXPECT_NEAR(s.v_end, v_t, 0.01 * v_t) << what << ": Stokes with buoyancy " << v_t << " m/s; without buoyancy "
                                        << p.rho_p * p.g * p.d * p.d / (18 * p.mu) << ", buoyancy doubled "
                                        << (p.rho_p - 2 * p.rho_f) * p.g * p.d * p.d / (18 * p.mu);
  EXPECT_NEAR(s.v_end, s.v_before, 1e-3 * v_t) << what << ": not yet terminal";
  EXPECT_LE(s.newton_error, 1e-10) << what << ": sum of forces sent to the DEM vs momentum given to the fluid";
  std::printf(
      "[settling_water] %s: v(%.3g s) = %.7f m/s, Stokes with buoyancy %.7f, error %+.3f%%; Newton error "
      "%.2e; %.1f s wall\n",
      what, s.t_end, s.v_end, v_t, 100 * (s.v_end / v_t - 1), s.newton_error, s.seconds);
}

}  // namespace

TEST(SettlingSphereWater, BuoyancyOfADenseFluidSetsTheTerminalVelocity) {
  const fs::path dir = pfc::test::copy_case_inputs("settling_sphere_water", "explicit", {"case.yaml"});
  const Physics p = physics_of(dir, "fluid");
  // The test is only as sharp as the density ratio: buoyancy must be a large share.
  ASSERT_GE(p.rho_f / p.rho_p, 0.3) << "the case no longer has a dense fluid";
  const Settled s = run_case(dir, "case.yaml", "fluid", "");
  expect_terminal(s, p, "explicit, 1 ms windows");
  if (!HasFailure()) fs::remove_all(dir);
}

TEST(SettlingSphereWater, ImplicitCouplingWithWindowsOfSixRelaxationTimes) {
  const fs::path dir = pfc::test::copy_case_inputs("settling_sphere_water", "implicit", {"case_implicit.yaml"});
  const Physics p = physics_of(dir, "fluid");
  const double window =
      value_in(read_file(dir / "case_implicit.yaml"), R"(window:\s*([-+.eE0-9]+))", "case_implicit.yaml");
  // Explicit drag held over a window is unstable beyond 2 relaxation times: the
  // implicit path is tested where it is needed.
  ASSERT_GE(window / p.relaxation_time(), 5) << "the window is no longer several relaxation times";
  const Settled s = run_case(dir, "case_implicit.yaml", "fluid_implicit", "_implicit");
  expect_terminal(s, p, "implicit, 10 ms windows");
  EXPECT_NE(read_file(dir / "fluid_implicit" / "constant" / "couplingProperties").find("coupling implicit;"),
            std::string::npos)
      << "the run's fluid was not set to implicit coupling";
  if (!HasFailure()) fs::remove_all(dir);
}
