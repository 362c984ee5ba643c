// Nothing goes wrong silently in the DEM (dem_adapter/particle_ledger.hpp,
// blowup_guard.hpp): pfc-liggghts (real LIGGGHTS) coupled through `pfc run` to
// the test fluid pfc-stokes-fluid (Stokes drag + buoyancy). A particle that
// LIGGGHTS drops because it left the box stops the run naming it (or, with
// --lost-particles warn, is counted and the run is not a plain success); a
// particle that speeds up without bound stops the run as an unstable coupling.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kBin = PFC_BIN_DIR;
const fs::path kCase = fs::path(PFC_SOURCE_DIR) / "cases" / "dem_stokes_settling";

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "'" << from << "' is not in the script";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

struct Spec {
  Spec(std::string name_, std::string script_, std::string dem_args_ = {})
      : name(std::move(name_)), script(std::move(script_)), dem_args(std::move(dem_args_)) {}
  std::string name;
  std::string script;
  std::string dem_args;          // extra arguments of pfc-liggghts, YAML flow items
  double rho_f = 10, mu = 1e-4;  // the test fluid
  double window = 1e-3, end = 0.02;
  std::string transport = "zmq";
};

struct Result {
  int exit_code = -1;
  std::string output, dem_log;
  fs::path dir;
};

class DemLostParticles : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kBin + "/pfc-liggghts") || !fs::exists(kBin + "/pfc-stokes-fluid"))
      GTEST_SKIP() << "pfc-liggghts is not built (LIGGGHTS not found)";
  }
  void TearDown() override {
    std::error_code ec;
    for (const auto& d : dirs_) {
      if (!HasFailure())
        fs::remove_all(d, ec);
      else
        std::printf("[ kept     ] %s\n", d.c_str());
    }
  }

  Result run(const Spec& s) {
    const fs::path dir = fs::temp_directory_path() / ("pfc-lost-" + s.name + "-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    dirs_.push_back(dir);
    std::ofstream(dir / "in.liggghts") << s.script;
    char numbers[128];
    std::snprintf(numbers, sizeof numbers, "  window: %.17g\n  end: %.17g\n", s.window, s.end);
    std::ofstream(dir / "case.yaml") << "pfc_case: 1\nname: lost-" << s.name << "\ntime:\n"
                                     << numbers << "transport:\n  type: " << s.transport
                                     << "\n  timeout: 20\n  connect_timeout: 60\n"
                                     << "scheme:\n  order: [dem, fluid]\ntrace:\n  enabled: false\nparticipants:\n"
                                     << "  - name: dem\n    role: dem\n    executable: " << kBin << "/pfc-liggghts\n"
                                     << "    args: [--script, in.liggghts"
                                     << (s.dem_args.empty() ? "" : ", " + s.dem_args) << "]\n"
                                     << "    dt: 1.0e-5\n    offers: [particle_state]\n    needs: [particle_forces]\n"
                                     << "  - name: fluid\n    role: fluid\n    executable: " << kBin
                                     << "/pfc-stokes-fluid\n"
                                     << "    args: [--rho, \"" << s.rho_f << "\", --mu, \"" << s.mu
                                     << "\", --gravity, \"0,0,-9.81\"]\n"
                                     << "    dt: " << s.window
                                     << "\n    offers: [particle_forces]\n    needs: [particle_state]\n";
    const std::string cmd = "timeout 300 " + kBin + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                            (dir / "pfc.out").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.output = read_text(dir / "pfc.out");
    r.dem_log = read_text(dir / "run" / "logs" / "dem.log");
    r.dir = dir;
    return r;
  }

 private:
  std::vector<fs::path> dirs_;
};

// The case's sphere (at z = 45 mm in a box up to 50 mm) plus a second one that
// the script shoots upward at `speed`: it crosses the top face within the first
// window and LIGGGHTS deletes it (boundary f f f, thermo_modify lost ignore).
std::string shooting_script(double speed) {
  std::string s = read_text(kCase / "in.liggghts");
  return replaced(s, "set             atom 1 diameter 1.0e-4 density 3000\n",
                  "create_atoms    1 single 0.001 0.0 0.04 units box\n"
                  "set             atom * diameter 1.0e-4 density 3000\n"
                  "velocity        all set 0.0 0.0 0.0\n"
                  "group           shot id 2\n"
                  "velocity        shot set 0.0 0.0 " +
                      std::to_string(speed) + "\n");
}

}  // namespace

TEST_F(DemLostParticles, ParticleShotOutOfTheBoxStopsTheRunNamingItAndWhereItWent) {
  const Result r = run({"stop", shooting_script(20.0)});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("participant 'dem' reported an error at sync point 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("LIGGGHTS lost particle tag 2 in window 0 (t = 0 to 0.001 s)"), std::string::npos)
      << r.output;
  // Last seen where the script put it, at the speed it gave it, heading out through the top.
  EXPECT_NE(r.output.find("tag 2 was last seen at the start of the window at x, y, z = 0.001, 0, 0.04 m moving at "
                          "v = 0, 0, 20 m/s (speed 20 m/s)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("through the box's z-high face (z = 0.05 m)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--lost-particles warn"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("finished"), std::string::npos) << r.output;
}

TEST_F(DemLostParticles, WithTheWarningOptionTheRunGoesOnCountsThemAndIsNoPlainSuccess) {
  const Result r = run({"warn", shooting_script(20.0), "--lost-particles, warn"});
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("finished: 20 windows"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 2, inserted 0, removed on request 0, lost 1, at the end 1"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("dem: WARNING: LIGGGHTS lost 1 particle(s) in 1 window(s), the first in window 0 (tag 2)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("not a plain success (exit code 4)"), std::string::npos) << r.output;
  // The per-window warning in the DEM's log, naming the particle.
  EXPECT_NE(r.dem_log.find("WARNING: LIGGGHTS lost particle tag 2 in window 0"), std::string::npos) << r.dem_log;
  EXPECT_NE(r.dem_log.find("1 lost so far (--lost-particles warn)"), std::string::npos) << r.dem_log;
}

// Under MPI the verdict comes from `pfc serve` through mpirun's exit code.
TEST_F(DemLostParticles, WarningsAreNoPlainSuccessOverTheMpiTransportEither) {
  Spec s{"warn-mpi", shooting_script(20.0), "--lost-particles, warn"};
  s.transport = "mpi";
  const Result r = run(s);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 2, inserted 0, removed on request 0, lost 1, at the end 1"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("not a plain success (exit code 4)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("MPI job of run"), std::string::npos) << "not reported as a failed job: " << r.output;
}

TEST_F(DemLostParticles, SettlingCaseLosesNothingAndStaysFarBelowTheSpeedLimit) {
  const Result r = run({"settling", read_text(kCase / "in.liggghts")});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 1, inserted 0, removed on request 0, lost 0, at the end 1"),
            std::string::npos)
      << r.output;
  // The default limit: the box's largest extent (50 mm) per window (1 ms).
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.output, m, std::regex(R"(largest particle speed \[m/s\] ([-+.eE0-9]+), limit \(--max-speed\) ([-+.eE0-9]+))")))
      << r.output;
  EXPECT_DOUBLE_EQ(std::stod(m[2]), 50.0);
  EXPECT_GT(std::stod(m[1]), 0.1);  // settling toward 0.163 m/s
  EXPECT_LT(std::stod(m[1]), 0.17);
}

// Explicit drag with a window of six relaxation times (water, as pfcFluidFoam
// would refuse it; the test fluid does not check) in a periodic box, so that
// nothing is lost: the velocity grows fivefold per window until the guard trips.
TEST_F(DemLostParticles, ExplicitDragBlowUpInAPeriodicBoxStopsAsUnstableCoupling) {
  std::string script = replaced(read_text(kCase / "in.liggghts"), "boundary        f f f", "boundary        p p p");
  script = replaced(script, "couple/cfd couple_every 100 mpi", "couple/cfd couple_every 1000 mpi");
  Spec s{"blowup", script};
  s.rho_f = 1000;
  s.mu = 1e-3;
  s.window = 1e-2;
  s.end = 0.2;  // 1000 DEM steps of 1e-5 s per 10 ms window
  const Result r = run(s);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(participant 'dem' reported an error at sync point [2-6] )")))
      << r.output;
  EXPECT_NE(r.output.find("unstable coupling at sync point"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle tag 1 moves at"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("above the limit of 5 m/s (the default: the DEM box's largest extent per coupling window "
                          "of 0.01 s)"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("Likely cause: explicit drag over a window longer than twice"), std::string::npos)
      << r.output;
  EXPECT_EQ(r.dem_log.find("lost"), std::string::npos) << r.dem_log;
}

TEST_F(DemLostParticles, MaxSpeedOptionSetsTheLimit) {
  const Result r = run({"maxspeed", read_text(kCase / "in.liggghts"), "--max-speed, \"0.05\""});
  EXPECT_EQ(r.exit_code, 1) << r.output;
  // Free fall with drag passes 0.05 m/s after about 6 ms.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(unstable coupling at sync point [3-9] )"))) << r.output;
  EXPECT_NE(r.output.find("above the limit of 0.05 m/s (--max-speed)"), std::string::npos) << r.output;
}
