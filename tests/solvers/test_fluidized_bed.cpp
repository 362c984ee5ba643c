// Bubbling fluidized bed with the real solvers (paper section 3.1, cases/fluidized_bed):
// 9240 spheres of 1.2 mm in a 44 x 10 x 120 mm bed, air at 0.9 m/s (3 U_mf), Beetstra
// drag, pfcFluidFoam (OpenFOAM) + pfc-liggghts (LIGGGHTS) through `pfc run`. The short
// case (0.2 s of settling in the DEM script, then 0.6 s coupled, 1200 windows) must
// finish, and (cases/fluidized_bed/README.md):
//  - the pressure drop normalised by the buoyant bed weight per area,
//    dP* = (dP - rho_f g H) / (N (rho_p - rho_f) V_p g / A), averages to 1.0 within
//    0.15 over the second half (the paper's Fig. 3);
//  - no particle leaves the mesh, and Newton's third law holds to 1e-10 in every window;
//  - window 1, the packed bed at 3 U_mf, carries the Beetstra fixed-bed pressure drop
//    of its packing within 5% (window 0 also accelerates the gas from rest);
//  - the gas pays what the particles get: the fluid force on all particles (as LIGGGHTS
//    applies it, dem/bed.txt) equals dP A - rho_f g H A within 2% of the bed weight on
//    average over the second half (the gas's own inertia and wall shear are < 0.1%).
// About 2-3.5 minutes here.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "pfc/models/drag_law.hpp"
#include "solver_test_support.hpp"

namespace fs = std::filesystem;
using pfc::test::read_file;
using pfc::test::Table;

namespace {

double value_in(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) {
    ADD_FAILURE() << pattern << " not found";
    return NAN;
  }
  return std::stod(m[1].str());
}

}  // namespace

TEST(FluidizedBed, ShortRunPressureDropCarriesTheBedWeight) {
  const fs::path dir = pfc::test::copy_case_inputs("fluidized_bed", "short", {"case.yaml"});

  // The physics, read from the case itself (paper Table 2).
  const std::string dem = read_file(dir / "dem" / "in.liggghts");
  const std::string transport = read_file(dir / "fluid" / "constant" / "transportProperties");
  const std::string case_file = read_file(dir / "case.yaml");
  const double n_particles = value_in(dem, R"(particles_in_region\s+(\d+))");
  const double r_p = value_in(dem, R"(radius constant\s+([-+.eE0-9]+))");
  const double rho_p = value_in(dem, R"(density constant\s+([-+.eE0-9]+))");
  const double rho_f = value_in(transport, R"(\brho\s+([-+.eE0-9]+);)");
  const double nu_f = value_in(transport, R"(\bnu\s+([-+.eE0-9]+);)");
  const double u_inlet =
      value_in(read_file(dir / "fluid" / "0" / "U"), R"(inlet\s*\{[^}]*uniform \(0 0 ([-+.eE0-9]+)\))");
  const double window = value_in(case_file, R"(window:\s*([-+.eE0-9]+))");
  const double end = value_in(case_file, R"(\bend:\s*([-+.eE0-9]+))");
  ASSERT_EQ(n_particles, 9240);
  const double g = 9.81, area = 0.044 * 0.010, height = 0.12, pi = 3.14159265358979323846;
  const double v_p = 4.0 / 3.0 * pi * r_p * r_p * r_p;
  const double weight = n_particles * (rho_p - rho_f) * v_p * g;  // buoyant, 0.0819 N
  const double weight_per_area = weight / area;                   // 186.2 Pa
  const double gas_column = rho_f * g * height;                   // 1.41 Pa

  const auto t0 = std::chrono::steady_clock::now();
  const auto run = pfc::test::run_pfc(dir / "case.yaml");
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const Table m = pfc::test::read_csv(dir / "fluid" / "postProcessing" / "pfc" / "monitors.csv");
  const std::size_t c_time = m.index("time"), c_particles = m.index("particles"), c_outside = m.index("outside"),
                    c_drop = m.index("pressure_drop"), c_newton = m.index("newton_relative_error");
  const auto windows = static_cast<std::size_t>(std::llround(end / window));
  ASSERT_EQ(m.rows.size(), windows) << "one monitor row per window";

  // Every window: all particles inside the mesh; the drag sent equals the momentum taken.
  double worst_newton = 0;
  std::size_t bad_rows = 0;
  for (const auto& row : m.rows) {
    const bool ok = row[c_particles] == n_particles && row[c_outside] == 0 && row[c_newton] <= 1e-10;
    if (!ok && ++bad_rows <= 5)
      ADD_FAILURE() << "window at t = " << row[c_time] << ": " << row[c_particles] << " particles, " << row[c_outside]
                    << " outside the fluid mesh, Newton's-third-law error " << row[c_newton];
    worst_newton = std::max(worst_newton, row[c_newton]);
  }
  EXPECT_EQ(bad_rows, 0u) << "windows with a lost particle or a Newton error > 1e-10";
  EXPECT_NE(run.output.find("finished: " + std::to_string(windows) + " windows"), std::string::npos) << run.output;
  EXPECT_NE(read_file(dir / "run" / "logs" / "dem.log").find("9240 particles at the end"), std::string::npos)
      << "the DEM lost particles";

  // dP* over the second half of the coupled run.
  std::vector<double> dp_star(m.rows.size());
  for (std::size_t i = 0; i < m.rows.size(); ++i) dp_star[i] = (m.rows[i][c_drop] - gas_column) / weight_per_area;
  const std::size_t half = m.rows.size() / 2;
  double sum = 0, sum2 = 0;
  for (std::size_t i = half; i < m.rows.size(); ++i) {
    sum += dp_star[i];
    sum2 += dp_star[i] * dp_star[i];
  }
  const double n = static_cast<double>(m.rows.size() - half);
  const double mean = sum / n, std_dev = std::sqrt(std::max(sum2 / n - mean * mean, 0.0));
  // Tolerance 0.15 (README.md): over a finite interval T the mean of dP* - 1 is the change
  // of the bed's vertical momentum over W T plus minus the share of the weight the DEM
  // walls carry by friction and contact (2-7% here); means over 0.3 s of the 3 s run
  // (case_long.yaml) after start-up ranged over 0.89-0.98, the 3 s means were 0.92-0.95.
  EXPECT_NEAR(mean, 1.0, 0.15) << "normalised pressure drop over the second half (t > " << m.rows[half][c_time]
                               << " s)";

  // Window 1: the settled bed, still packed, at 3 U_mf (window 0 also accelerates the
  // gas from rest, about 1.4 W more, with the drag coefficient of gas at rest: README.md).
  // Beetstra's fixed-bed pressure drop of a uniform packing of the bed's mean void
  // fraction (model A: dP/L = n Ksl u / eps with u = U/eps), from the bed height 2 z_cm
  // at the end of settling (dem/bed.txt's first row).
  const Table bed = pfc::test::read_print_file(dir / "dem" / "bed.txt");
  ASSERT_EQ(bed.rows.size(), m.rows.size()) << "dem/bed.txt: one row per window";
  const std::vector<double> z_cm = bed.column("z_cm"), fluid_force = bed.column("F_fluid_z");
  const double bed_height = 2 * z_cm[0];
  const double eps = 1 - n_particles * v_p / (area * bed_height);
  const auto beetstra = pfc::models::make_drag_law("beetstra");
  const double slip = u_inlet / eps;
  const double ksl = beetstra->ksl({eps, 2 * r_p, rho_f, rho_f * nu_f, slip});
  const double fixed_bed = (1 - eps) / v_p * ksl * slip / eps * bed_height / weight_per_area;
  // Tolerance 5%: +-0.01 in eps moves the reference by -8..+9%, and a cell velocity
  // decoupled from the flux at the bed's edges (the linear face values before
  // seriesFaceInterpolation.H) fell 15% short (README.md has the measured values).
  ASSERT_GE(dp_star.size(), 2u);
  EXPECT_NEAR(dp_star[1], fixed_bed, 0.05 * fixed_bed)
      << "packed bed in window 1 (eps " << eps << ", height " << bed_height << " m): dP* " << dp_star[1]
      << " (window 0: " << dp_star[0] << ")";

  // The momentum balance of the gas: what the particles get from the gas in DEM window
  // k + 1 (LIGGGHTS' total of the force it applies, computed by the fluid in window k)
  // against the pressure drop of window k minus the gas column's weight.
  double imbalance = 0;
  for (std::size_t k = half; k + 1 < m.rows.size(); ++k)
    imbalance += (fluid_force[k + 1] - (m.rows[k][c_drop] - gas_column) * area) / weight;
  imbalance /= static_cast<double>(m.rows.size() - 1 - half);
  EXPECT_NEAR(imbalance, 0.0, 0.02) << "mean (fluid force on the particles - (dP - rho_f g H) A) / W over the second "
                                       "half: the gas does not pay for the force the particles get";

  std::printf(
      "[fluidized_bed] %zu windows in %.0f s wall: dP* window 1 %.3f (Beetstra fixed bed %.3f, eps %.3f; "
      "window 0 %.3f), second half mean %.3f std %.3f; gas momentum imbalance %+.4f W; Newton error <= %.2e\n",
      m.rows.size(), wall, dp_star[1], fixed_bed, eps, dp_star[0], mean, std_dev, imbalance, worst_newton);
  if (!HasFailure()) fs::remove_all(dir);
}
