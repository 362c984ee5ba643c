// pfc-rigidbody coupled through `pfc run` with a participant that sends it
// body_traction: pfc-dummy in the fluid role (test_participants/), whose
// arrays are known functions of the window. The body uses in window k the
// traction computed in window k-1 (none in window 0), as protocols/fields.md
// says, and moves under it exactly as a constant force and torque over the
// window give; an acceleration above guard.max_acceleration stops the run
// naming the sync point; a body held until constraint.release_time stays at
// rest through the windows before it, whatever it receives, and the guard
// waits for the release.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../../test_participants/dummy_data.hpp"

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

constexpr double kWindow = 1e-3;
constexpr int kWindows = 20;

// `extra`: more of the body's input (guard, gravity, constraint).
fs::path write_case(const std::string& tag, const std::string& extra) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-rigid-coupled-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "body.yaml") << "body: {shape: sphere, radius: 0.1, mass: 1.0, position: [0, 0, 0]}\n"
                                   << extra << "output: {trajectory: trajectory.csv}\n";
  std::ofstream(dir / "case.yaml") << "pfc_case: 1\nname: rigid_coupled\n"
                                   << "time: {window: 1.0e-3, end: 2.0e-2}\n"
                                   << "transport: {type: zmq, timeout: 20, connect_timeout: 30}\n"
                                   << "scheme: {type: serial_staggered, order: [body, fluid]}\n"
                                   << "participants:\n"
                                   << "  - {name: body, role: body, executable: " << PFC_BIN_DIR
                                   << "/pfc-rigidbody, args: [--input, body.yaml], dt: 1.0e-3, "
                                      "offers: [body_kinematics], needs: [body_traction]}\n"
                                   << "  - {name: fluid, role: fluid, executable: " << PFC_BIN_DIR
                                   << "/pfc-dummy, args: [--elements, \"6\"], dt: 1.0e-3, "
                                      "offers: [body_traction], needs: []}\n";
  return dir;
}

struct Result {
  int exit_code = -1;
  std::string output;
};

Result pfc_run(const fs::path& dir) {
  const std::string cmd = std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                          (dir / "pfc.out").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(dir / "pfc.out")};
}

// The trajectory's rows, columns by the header's names.
std::vector<std::vector<double>> rows_of(const fs::path& file, std::vector<std::string>& names) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) names.push_back(c);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(std::stod(c));
    rows.push_back(row);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& names, const std::string& name) {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(RigidbodyCoupled, UsesTheTractionOfThePreviousWindowAndMovesUnderIt) {
  const fs::path dir = write_case("timing", "");
  const Result r = pfc_run(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> names;
  const auto rows = rows_of(dir / "trajectory.csv", names);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kWindows + 1));  // t = 0 and one per window
  const char* force[6] = {"fluid_fx", "fluid_fy", "fluid_fz", "fluid_tx", "fluid_ty", "fluid_tz"};
  const double inertia = 0.4 * 1.0 * 0.1 * 0.1;  // solid sphere, m = 1 kg, R = 0.1 m
  double vx = 0, wz = 0;
  std::vector<double> sent(6);
  for (int k = 0; k < kWindows; ++k) {
    const auto& row = rows[static_cast<std::size_t>(k + 1)];
    EXPECT_NEAR(row[column(names, "t")], (k + 1) * kWindow, 1e-12);
    if (k == 0) {
      for (const char* f : force) EXPECT_EQ(row[column(names, f)], 0.0) << "window 0 has no traction yet";
    } else {
      pfc::dummy::fill("body_traction", static_cast<std::uint64_t>(k - 1), sent);
      for (int i = 0; i < 6; ++i) EXPECT_NEAR(row[column(names, force[i])], sent[static_cast<std::size_t>(i)], 1e-9);
      vx += kWindow * sent[0] / 1.0;
      wz += kWindow * sent[5] / inertia;
    }
    // A constant force and torque over the window: velocity Verlet is exact.
    EXPECT_NEAR(row[column(names, "vx")], vx, 1e-9 * (1 + vx)) << "window " << k;
    EXPECT_NEAR(row[column(names, "wz")], wz, 1e-9 * (1 + wz)) << "window " << k;
  }
  fs::remove_all(dir);
}

TEST(RigidbodyCoupled, AnAccelerationAboveTheGuardsBoundStopsTheRun) {
  // The dummy's traction of window k lies in [k, k+1) N on 1 kg.
  const fs::path dir = write_case("guard", "guard: {max_acceleration: 5.5}\n");
  const Result r = pfc_run(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'body'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("above guard.max_acceleration = 5.5 m/s2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("use a denser body"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

// Released at 10.5 ms, inside window 10 (one body step per window): the step
// that crosses the release moves the body for its second half only.
constexpr double kRelease = 10.5e-3;
const std::string kHeld = "constraint: {type: free, release_time: 0.0105}\n";

TEST(RigidbodyCoupled, AHeldBodyStaysAtRestUntilItsRelease) {
  const fs::path dir = write_case("release", kHeld);
  const Result r = pfc_run(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string log = read_file(dir / "run/logs/body.log");  // pfc-rigidbody's own output
  EXPECT_NE(log.find("held at rest until t = 0.0105 s (constraint.release_time)"), std::string::npos) << log;
  std::vector<std::string> names;
  const auto rows = rows_of(dir / "trajectory.csv", names);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kWindows + 1));
  std::vector<double> sent(6);
  double vx = 0;
  for (int k = 0; k < kWindows; ++k) {
    const auto& row = rows[static_cast<std::size_t>(k + 1)];
    const double start = k * kWindow, end = start + kWindow;
    if (end <= kRelease) {
      EXPECT_EQ(row[column(names, "x")], 0.0) << "window " << k;
      EXPECT_EQ(row[column(names, "vx")], 0.0) << "window " << k;
      EXPECT_EQ(row[column(names, "wz")], 0.0) << "window " << k;
      continue;
    }
    pfc::dummy::fill("body_traction", static_cast<std::uint64_t>(k - 1), sent);
    vx += (end - std::max(start, kRelease)) * sent[0] / 1.0;
    EXPECT_NEAR(row[column(names, "vx")], vx, 1e-9 * (1 + vx)) << "window " << k;
    EXPECT_GT(std::abs(row[column(names, "wz")]), 0.0) << "window " << k << ": free, the torque turns it";
  }
  fs::remove_all(dir);
}

TEST(RigidbodyCoupled, TheGuardWaitsForTheRelease) {
  // Tractions of 1 to 10 N on 1 kg reach the body while it is held (windows 0-10):
  // above the bound, but nothing can grow. Window 11 is the first it moves in.
  const fs::path dir = write_case("release-guard", kHeld + "guard: {max_acceleration: 5.5}\n");
  const Result r = pfc_run(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("sync point 11: the body's acceleration"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace

// Window 0 comes before the fluid's first traction: the fluid holds the body
// (a traction that balances gravity), so a body released at rest stays at
// rest for that window instead of starting with a window of free fall.
TEST(RigidbodyCoupled, FluidHoldsTheBodyInTheStartUpWindow) {
  const fs::path dir = write_case("startup", "gravity: [0, 0, -9.81]\n");
  const Result r = pfc_run(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<std::string> names;
  const auto rows = rows_of(dir / "trajectory.csv", names);
  ASSERT_EQ(rows.size(), static_cast<std::size_t>(kWindows + 1));
  EXPECT_NEAR(rows[1][column(names, "fluid_fz")], 9.81, 1e-12) << "the held body's traction is its weight";
  EXPECT_EQ(rows[1][column(names, "vz")], 0.0);
  EXPECT_EQ(rows[1][column(names, "z")], 0.0);
  // From window 1 on, the received traction and gravity move it.
  std::vector<double> sent(6);
  double vz = 0;
  for (int k = 1; k < kWindows; ++k) {
    pfc::dummy::fill("body_traction", static_cast<std::uint64_t>(k - 1), sent);
    vz += kWindow * (sent[2] / 1.0 - 9.81);
    EXPECT_NEAR(rows[static_cast<std::size_t>(k + 1)][column(names, "vz")], vz, 1e-9 * (1 + std::abs(vz)))
        << "window " << k;
  }
  fs::remove_all(dir);
}
