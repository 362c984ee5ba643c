// Explicit drag beyond its stability limit, with the real solvers (pfcFluidFoam +
// pfc-liggghts): cases/stability_explicit_drag, the settling sphere in water
// (rho_f 1000, mu 1e-3; d 100 um, rho_p 3000, 5 mm cells) with a coupling window
// of 10 ms, six particle relaxation times (tau_p = rho_p d^2 / (18 mu) = 1.67 ms).
// Explicit: the fluid stops the run before the first window's forces are sent,
// before any particle is thrown out of the box; implicit: the same case settles
// at the Stokes terminal velocity.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <sstream>

#include "solver_test_support.hpp"

namespace {

using namespace pfc::test;

constexpr double kRhoP = 3000, kRhoF = 1000, kMu = 1e-3, kD = 100e-6, kG = 9.81, kWindow = 1e-2;
constexpr double kPi = 3.14159265358979323846;

bool solvers_built() {
  return fs::exists(fs::path(PFC_BIN_DIR) / "pfcFluidFoam") && fs::exists(fs::path(PFC_BIN_DIR) / "pfc-liggghts");
}

fs::path stability_case(const std::string& tag) {
  return copy_case_inputs("stability_explicit_drag", tag, {"case.yaml"});
}

// The case with implicit drag: the fluid's coupling key, the DEM's force fix and
// argument, and the field in the case file.
void make_implicit(const fs::path& dir) {
  edit(dir / "fluid" / "constant" / "couplingProperties", R"(coupling\s+explicit;)", "coupling implicit;");
  edit(dir / "dem" / "in.liggghts", R"(couple/cfd/force\n)", "couple/cfd/force/implicit\n");
  edit(dir / "case.yaml", R"(offers: \[particle_forces\])", "offers: [particle_forces, particle_drag_implicit]");
  edit(dir / "case.yaml", R"(needs: \[particle_forces\])", "needs: [particle_forces, particle_drag_implicit]");
  edit(dir / "case.yaml", R"(args: \[--script, in.liggghts\])", "args: [--script, in.liggghts, --coupling, implicit]");
}

}  // namespace

TEST(StabilityExplicitDrag, WaterWith10msWindowsIsStoppedBeforeAnyForceIsSent) {
  if (!solvers_built()) GTEST_SKIP() << "pfcFluidFoam or pfc-liggghts not built";
  const fs::path dir = stability_case("explicit");
  const PfcRun r = run_pfc(dir / "case.yaml");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // The analytic ratio: Stokes Ksl = 3 pi mu d, m_p = rho_p pi d^3 / 6: window / tau_p = 6.0.
  const double ksl = 3 * kPi * kMu * kD, mass = kRhoP * kPi * kD * kD * kD / 6;
  const double ratio = ksl * kWindow / mass;
  EXPECT_NEAR(ratio, 6.0, 1e-12);
  EXPECT_NE(r.output.find("participant 'fluid' reported an error at sync point 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("explicit drag beyond its stability limit at sync point 0"), std::string::npos) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(the coupling window 0\.01 s is ([0-9.]+) times that)")))
      << r.output;
  EXPECT_NEAR(std::stod(m[1]), ratio, 1e-3 * ratio) << "the ratio the message names";
  EXPECT_NE(r.output.find("particle tag 1 "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("`coupling implicit;`"), std::string::npos) << r.output;
  // The window the message computes: below 2 tau_p = 3.33 ms.
  EXPECT_NE(r.output.find("a coupling window below 0.00333333 s"), std::string::npos) << r.output;
  // Stopped before the particle could leave: the DEM lost nothing (its log says
  // nothing of a loss) and it never moved more than one window of free fall.
  const std::string dem = read_file(dir / "run" / "logs" / "dem.log");
  EXPECT_EQ(dem.find("lost"), std::string::npos) << dem;
  std::istringstream rows(read_file(dir / "dem" / "particle_velocity.txt"));
  std::string line;
  double fastest = 0;
  int n = 0;
  while (std::getline(rows, line)) {
    if (line.empty() || line[0] == '#') continue;
    double t = 0, y = 0, vy = 0;
    std::istringstream(line) >> t >> y >> vy;
    fastest = std::max(fastest, std::abs(vy));
    ++n;
  }
  EXPECT_GT(n, 0);
  EXPECT_LE(fastest, kG * kWindow * 1.0001) << "no force was applied: at most free fall over one window";
}

TEST(StabilityExplicitDrag, SameCaseImplicitSettlesAtTheStokesVelocityWithin1Percent) {
  if (!solvers_built()) GTEST_SKIP() << "pfcFluidFoam or pfc-liggghts not built";
  const fs::path dir = stability_case("implicit");
  make_implicit(dir);
  const PfcRun r = run_pfc(dir / "case.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("finished: 20 windows"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 1, inserted 0, removed on request 0, lost 0, at the end 1"),
            std::string::npos)
      << r.output;
  // Reported, never refused: window / tau_p is 6 here too.
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.output, m, std::regex(R"(largest window / tau_p \(implicit drag: no limit\) ([0-9.]+))")))
      << r.output;
  EXPECT_NEAR(std::stod(m[1]), 6.0, 0.01);
  std::istringstream rows(read_file(dir / "dem" / "particle_velocity.txt"));
  std::string line, last;
  while (std::getline(rows, line))
    if (!line.empty() && line[0] != '#') last = line;
  double t = 0, y = 0, vy = 0;
  std::istringstream(last) >> t >> y >> vy;
  const double v_t = (kRhoP - kRhoF) * kG * kD * kD / (18 * kMu);  // Stokes, the case's drag law
  std::printf(
      "[ measured ] water, 10 ms windows, implicit: v(%.3g s) = %.7g m/s, Stokes v_t = %.7g m/s, error %+.3f %%\n", t,
      -vy, v_t, 100 * (-vy / v_t - 1));
  EXPECT_GT(t, 0.19);
  EXPECT_NEAR(-vy, v_t, 0.01 * v_t);
}
