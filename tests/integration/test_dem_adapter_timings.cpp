// pfc-liggghts' timings file (docs/dem-adapter.md, "Timings per window"): one row
// per window, the pieces inside the window's clock interval, the windows in order
// on one clock. benchmarks/bench_fluidized_bed builds its time split on this.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

// Rows of a CSV file as column name -> value.
std::vector<std::map<std::string, double>> read_csv(const fs::path& path, std::vector<std::string>& columns) {
  std::ifstream in(path);
  std::string line, cell;
  std::getline(in, line);
  std::istringstream head(line);
  while (std::getline(head, cell, ',')) columns.push_back(cell);
  std::vector<std::map<std::string, double>> rows;
  while (std::getline(in, line)) {
    std::istringstream values(line);
    std::map<std::string, double> row;
    for (const auto& c : columns) {
      std::getline(values, cell, ',');
      row[c] = std::stod(cell);
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

TEST(DemAdapterTimings, OneRowPerWindowWithItsPiecesInsideItsClockInterval) {
  const fs::path source = fs::path(PFC_SOURCE_DIR) / "cases" / "dem_stokes_settling";
  if (!fs::exists(std::string(PFC_BIN_DIR) + "/pfc-liggghts")) {
    // In CI every dependency is there: a missing adapter is a failure, not a skip.
    const char* ci = std::getenv("CI");
    if (ci != nullptr && (std::string(ci) == "true" || std::string(ci) == "1"))
      FAIL() << "pfc-liggghts is not built in " << PFC_BIN_DIR << " (CI=true: LIGGGHTS is required)";
    GTEST_SKIP() << "pfc-liggghts not built";
  }
  const fs::path dir = fs::temp_directory_path() / ("pfc-dem-timings-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"case.yaml", "in.liggghts"}) fs::copy_file(source / f, dir / f);
  const std::string cmd = std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                          (dir / "pfc.out").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << (dir / "pfc.out");

  std::vector<std::string> columns;
  const auto rows = read_csv(dir / "pfc-liggghts-timings.csv", columns);
  EXPECT_EQ(columns, (std::vector<std::string>{"window", "time", "particles", "dem_steps", "clock_window_start",
                                               "clock_window_end", "seconds_liggghts", "seconds_adapter",
                                               "seconds_client_wait", "seconds_client_send"}));
  ASSERT_EQ(rows.size(), 150u);  // end 0.15 s, window 1 ms
  double previous_end = 0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const auto& r = rows[k];
    EXPECT_EQ(r.at("window"), static_cast<double>(k));
    EXPECT_EQ(r.at("particles"), 1);
    EXPECT_EQ(r.at("dem_steps"), 100);
    const double interval = r.at("clock_window_end") - r.at("clock_window_start");
    EXPECT_GT(interval, 0) << "window " << k;
    EXPECT_GT(r.at("seconds_liggghts"), 0) << "window " << k;
    // The pieces are disjoint parts of the window (the wait lies before it).
    EXPECT_LE(r.at("seconds_liggghts") + r.at("seconds_adapter") + r.at("seconds_client_send"), interval * 1.0001)
        << "window " << k;
    // Waiting for the fluid ends where the window starts, after the last window ended.
    EXPECT_GE(r.at("clock_window_start") - r.at("seconds_client_wait"), previous_end - 1e-6) << "window " << k;
    previous_end = r.at("clock_window_end");
  }
  fs::remove_all(dir);
}
