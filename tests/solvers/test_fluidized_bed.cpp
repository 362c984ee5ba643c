// Bubbling fluidized bed with the real solvers (paper section 3.1, cases/fluidized_bed):
// 9240 spheres of 1.2 mm in a 44 x 10 x 120 mm bed, air at 0.9 m/s, Beetstra drag,
// pfcFluidFoam (OpenFOAM) + pfc-liggghts (LIGGGHTS) through `pfc run`. The short
// case (0.2 s of settling in the DEM script, then 0.8 s coupled, 1600 windows)
// must finish; the pressure drop over the bed normalised by the buoyant bed
// weight per area must average to 1.0 within 0.15 over the second half (the
// paper's Fig. 3); no particle may leave the mesh; Newton's third law must hold
// to 1e-10 in every window. About 3-4 minutes here.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// The monitors of pfcFluidFoam, one row per window, by column name.
struct Monitors {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int column(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Monitors read_monitors(const fs::path& p) {
  Monitors m;
  std::ifstream in(p);
  std::string line;
  if (!std::getline(in, line)) return m;
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) m.names.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(std::stod(c));
    if (row.size() == m.names.size()) m.rows.push_back(row);
  }
  return m;
}

// The case's input files only (no outputs of earlier runs in the source folder).
fs::path copy_case(const std::string& name) {
  const fs::path src = fs::path(PFC_SOURCE_DIR) / "cases" / "fluidized_bed";
  const fs::path dir = fs::temp_directory_path() / ("pfc-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "dem");
  fs::create_directories(dir / "fluid" / "constant");
  fs::copy_file(src / "case.yaml", dir / "case.yaml");
  fs::copy_file(src / "dem" / "in.liggghts", dir / "dem" / "in.liggghts");
  fs::copy(src / "fluid" / "0", dir / "fluid" / "0", fs::copy_options::recursive);
  fs::copy(src / "fluid" / "system", dir / "fluid" / "system", fs::copy_options::recursive);
  for (const char* f : {"couplingProperties", "g", "transportProperties"})
    fs::copy_file(src / "fluid" / "constant" / f, dir / "fluid" / "constant" / f);
  return dir;
}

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
  const fs::path dir = copy_case("fluidized-bed");

  // The physics, read from the case itself (README.md, paper Table 2).
  const std::string dem = read_file(dir / "dem" / "in.liggghts");
  const std::string transport = read_file(dir / "fluid" / "constant" / "transportProperties");
  const double n_particles = value_in(dem, R"(particles_in_region\s+(\d+))");
  const double r_p = value_in(dem, R"(radius constant\s+([-+.eE0-9]+))");
  const double rho_p = value_in(dem, R"(density constant\s+([-+.eE0-9]+))");
  const double rho_f = value_in(transport, R"(\brho\s+([-+.eE0-9]+);)");
  const double window = value_in(read_file(dir / "case.yaml"), R"(window:\s*([-+.eE0-9]+))");
  const double end = value_in(read_file(dir / "case.yaml"), R"(\bend:\s*([-+.eE0-9]+))");
  ASSERT_EQ(n_particles, 9240);
  const double g = 9.81, area = 0.044 * 0.010, height = 0.12, pi = 3.14159265358979323846;
  const double v_p = 4.0 / 3.0 * pi * r_p * r_p * r_p;
  const double weight_per_area = n_particles * (rho_p - rho_f) * v_p * g / area;  // 186.2 Pa
  const double gas_column = rho_f * g * height;                                      // 1.41 Pa

  const auto t0 = std::chrono::steady_clock::now();
  const std::string cmd = std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                          (dir / "pfc.out").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string output = read_file(dir / "pfc.out");
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << output;

  const Monitors m = read_monitors(dir / "fluid" / "postProcessing" / "pfc" / "monitors.csv");
  const int c_time = m.column("time"), c_particles = m.column("particles"), c_outside = m.column("outside"),
            c_drop = m.column("pressure_drop"), c_newton = m.column("newton_relative_error");
  ASSERT_GE(std::min({c_time, c_particles, c_outside, c_drop, c_newton}), 0) << "monitors.csv columns changed";
  const auto windows = static_cast<std::size_t>(std::llround(end / window));
  ASSERT_EQ(m.rows.size(), windows) << "one monitor row per window";

  // Every window: all particles inside the mesh; drag sent equals momentum taken.
  double worst_newton = 0;
  for (const auto& row : m.rows) {
    EXPECT_EQ(row[c_particles], n_particles) << "at t = " << row[c_time];
    EXPECT_EQ(row[c_outside], 0) << "particles outside the fluid mesh at t = " << row[c_time];
    EXPECT_LE(row[c_newton], 1e-10) << "Newton's third law at t = " << row[c_time];
    worst_newton = std::max(worst_newton, row[c_newton]);
  }
  EXPECT_NE(read_file(dir / "run" / "logs" / "dem.log").find("9240 particles at the end"), std::string::npos)
      << "the DEM lost particles";

  // Normalised pressure drop dP* = (dP - rho_f g H) / (buoyant bed weight per area),
  // averaged over the second half of the coupled run.
  double sum = 0, sum2 = 0, first = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < m.rows.size(); ++i) {
    const double dp_star = (m.rows[i][c_drop] - gas_column) / weight_per_area;
    if (i == 0) first = dp_star;
    if (i < m.rows.size() / 2) continue;
    sum += dp_star;
    sum2 += dp_star * dp_star;
    ++n;
  }
  const double mean = sum / n, std_dev = std::sqrt(std::max(sum2 / n - mean * mean, 0.0));
  // Tolerance 0.15 (README.md): over a finite interval the mean of dP A - W is the change
  // of the bed's vertical momentum per time plus what the walls carry by friction;
  // 0.4 s windows of the 3 s run (case_long.yaml) after start-up averaged 0.86-1.03.
  EXPECT_NEAR(mean, 1.0, 0.15) << "normalised pressure drop over the second half";
  // A packed bed at 3 U_mf first carries several times its weight (Ergun/Beetstra).
  EXPECT_GT(first, 2.0) << "the gas should first lift the packed bed";
  std::printf("[fluidized_bed] %zu windows in %.0f s wall: dP* first window %.3f, second half mean %.3f std %.3f; "
              "Newton error <= %.2e\n",
              m.rows.size(), wall, first, mean, std_dev, worst_newton);
  fs::remove_all(dir);
}
