// Single particle settling with the real solvers: pfcFluidFoam (OpenFOAM) and
// pfc-liggghts (LIGGGHTS) through `pfc run`. The terminal velocity must match
// the value of the drag law in use within 1% (cases/settling_sphere/README.md): the analytic
// Stokes value, the published numbers in that README, and for a sweep of
// particle Reynolds numbers 0.1..1000 across the drag laws, the root of the
// law's force balance.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include "pfc/models/drag_law.hpp"
#include "pfc/models/particle_fluid.hpp"
#include "solver_test_support.hpp"

namespace fs = std::filesystem;

namespace {

using pfc::test::edit;
using pfc::test::read_file;

struct Settling {
  std::string law = "stokes";
  double d = 1e-4, rho_p = 3000, rho_f = 10, mu = 1e-4;
  double end = 0.2;
  // Box 0.04 x 0.1 x 0.04 m with 1 cm cells instead of the case's 2.5 mm: the
  // fluid a particle drags along in its cell grows with d / cell size and biases
  // the slip velocity (2.9% at Re 0.1 with d/h = 0.04); d/h = 0.005 keeps it small.
  bool wide = false;
};

struct Outcome {
  int exit_code = -1;
  std::string output;
  double v_end = NAN, v_before = NAN;  // settling speed at the end and 0.05 s earlier [m/s]
  double newton_error = NAN;           // largest Newton's-third-law error of the run
};

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Outcome run_settling(const std::string& name, const Settling& s) {
  const fs::path dir = pfc::test::copy_case("settling_sphere", name);
  edit(dir / "fluid/constant/couplingProperties", R"(dragLaw\s+\w+;)", "dragLaw " + s.law + ";");
  edit(dir / "fluid/constant/transportProperties", R"(nu\s+[-+.eE0-9]+;)", "nu " + number(s.mu / s.rho_f) + ";");
  edit(dir / "fluid/constant/transportProperties", R"(rho\s+[-+.eE0-9]+;)", "rho " + number(s.rho_f) + ";");
  edit(dir / "dem/in.liggghts", R"(set\s+atom 1 diameter \S+ density \S+)",
       "set atom 1 diameter " + number(s.d) + " density " + number(s.rho_p));
  if (s.wide) {
    std::string mesh = read_file(dir / "fluid/system/blockMeshDict");
    mesh = std::regex_replace(mesh, std::regex(R"(0\.05)"), "0.1");
    mesh = std::regex_replace(mesh, std::regex(R"(0\.01)"), "0.04");
    mesh = std::regex_replace(mesh, std::regex(R"(\(4 20 4\))"), "(4 10 4)");
    std::ofstream(dir / "fluid/system/blockMeshDict") << mesh;
    edit(dir / "dem/in.liggghts", R"(block 0 0.01 0 0.05 0 0.01)", "block 0 0.04 0 0.1 0 0.04");
    // Neighbour bins scale with the skin: keep their number small in the larger box.
    edit(dir / "dem/in.liggghts", R"(neighbor\s+0.0001 bin)", "neighbor 0.002 bin");
    edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005)",
         "create_atoms 1 single 0.02 0.09 0.02");
  } else {
    edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005)",
         "create_atoms 1 single 0.005 0.045 0.005");
  }
  edit(dir / "case.yaml", R"(end: [0-9.eE+-]+)", "end: " + number(s.end));

  Outcome o;
  const auto run = pfc::test::run_pfc(dir / "case.yaml");
  o.exit_code = run.exit_code;
  o.output = run.output;
  if (o.exit_code != 0) return o;
  // LIGGGHTS prints t, y, vy every window (fix print in the case's script).
  const auto velocity = pfc::test::read_print_file(dir / "dem" / "particle_velocity.txt");
  const auto t = velocity.column("t"), vy = velocity.column("vy");
  if (t.empty()) throw std::runtime_error((dir / "dem" / "particle_velocity.txt").string() + ": no rows");
  o.v_end = -vy.back();
  o.v_before = NAN;
  for (std::size_t i = 0; i < t.size(); ++i)
    if (t[i] <= t.back() - 0.05 + 1e-9) o.v_before = -vy[i];
  const auto monitors = pfc::test::read_csv(dir / "fluid/postProcessing/pfc/monitors.csv");
  const auto newton = monitors.column("newton_relative_error");
  if (newton.empty()) throw std::runtime_error((dir / "fluid/postProcessing/pfc/monitors.csv").string() + ": no rows");
  o.newton_error = *std::max_element(newton.begin(), newton.end());
  return o;
}

}  // namespace

// cases/settling_sphere/README.md: d 100 um, rho_p 3000, rho_f 10, mu 1e-4: Stokes 0.1630 m/s (analytic
// (rho_p - rho_f) g d^2 / (18 mu)), Schiller-Naumann 0.1373, Di Felice 0.1286.
TEST(SettlingSphere, StokesTerminalVelocityWithinOnePercentOfAnalytic) {
  const Settling s;
  const double analytic = (s.rho_p - s.rho_f) * 9.81 * s.d * s.d / (18 * s.mu);
  const auto o = run_settling("stokes", s);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NEAR(o.v_end, analytic, 0.01 * analytic) << "analytic " << analytic;
  EXPECT_NEAR(o.v_end, o.v_before, 0.003 * analytic) << "not yet terminal";
  EXPECT_LE(o.newton_error, 1e-10) << "sum of forces sent to the DEM vs momentum given to the fluid";
  std::printf("[settling] stokes: v = %.6f m/s, analytic %.6f, error %+.3f%%\n", o.v_end, analytic,
              100 * (o.v_end / analytic - 1));
}

TEST(SettlingSphere, SchillerNaumannAndDiFeliceMatchTheValidationNumbers) {
  for (const auto& [law, reference] :
       std::vector<std::pair<std::string, double>>{{"schiller_naumann", 0.1373}, {"di_felice", 0.1286}}) {
    Settling s;
    s.law = law;
    const auto o = run_settling(law, s);
    ASSERT_EQ(o.exit_code, 0) << o.output;
    EXPECT_NEAR(o.v_end, reference, 0.01 * reference) << law;
    std::printf("[settling] %s: v = %.6f m/s, reference %.4f, error %+.3f%%\n", law.c_str(), o.v_end, reference,
                100 * (o.v_end / reference - 1));
  }
}

// Re from 0.1 to 1000: the fluid viscosity sets Re at a settling speed of about
// 0.15 m/s, the particle density the force balance of the law (at eps = 1).
TEST(SettlingSphere, ReynoldsSweepAcrossDragLaws) {
  const double g = 9.81, rho_f = 10, d = 5e-5, v_target = 0.15;
  for (const std::string law : {"schiller_naumann", "di_felice", "beetstra", "koch_hill", "ergun_wen_yu"}) {
    const auto drag = pfc::models::make_drag_law(law);
    for (const double re : {0.1, 1.0, 10.0, 100.0, 1000.0}) {
      Settling s;
      s.law = law;
      s.d = d;
      s.rho_f = rho_f;
      s.mu = rho_f * v_target * d / re;
      // Density for which the law's drag at v_target balances the net weight.
      pfc::models::DragInput in{1.0, d, rho_f, s.mu, v_target};
      const double vp = pfc::models::particle_volume(d);
      s.rho_p = rho_f + drag->ksl(in) * v_target / (vp * g);
      s.end = 0.25;
      s.wide = true;
      const auto ref = pfc::models::terminal_velocity(*drag, {d, s.rho_p, rho_f, s.mu, g});
      const auto o = run_settling(law + "-re" + number(re), s);
      ASSERT_EQ(o.exit_code, 0) << o.output;
      EXPECT_NEAR(o.v_end, ref.velocity, 0.01 * ref.velocity) << law << " at Re " << ref.reynolds;
      EXPECT_NEAR(o.v_end, o.v_before, 0.003 * ref.velocity) << law << " at Re " << ref.reynolds << ": not terminal";
      std::printf("[settling] %-16s Re %7.3g: rho_p %9.4g, v = %.6f m/s, law %.6f, error %+.3f%%\n", law.c_str(),
                  ref.reynolds, s.rho_p, o.v_end, ref.velocity, 100 * (o.v_end / ref.velocity - 1));
    }
  }
}
