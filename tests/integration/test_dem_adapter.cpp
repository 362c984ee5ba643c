// The DEM adapter pfc-liggghts (dem_adapter/): the user's LIGGGHTS script coupled
// through `pfc run` (real coupler, ZeroMQ) to the test fluid pfc-stokes-fluid
// (Stokes drag + buoyancy on each particle). Checks the settling velocity of a
// sphere against the analytic Stokes value, particles appearing and leaving,
// and the messages for scripts and data that cannot be coupled.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "pfc/protocol/header.hpp"
#include "pfc/trace/trace_reader.hpp"

namespace fs = std::filesystem;
using pfc::protocol::MessageKind;

namespace {

const std::string kBin = PFC_BIN_DIR;
const fs::path kCase = fs::path(PFC_SOURCE_DIR) / "cases" / "dem_stokes_settling";

// Folders written by the current test; removed when it passes.
std::vector<fs::path>& test_folders() {
  static std::vector<fs::path> folders;
  return folders;
}

fs::path fresh_folder(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-dem-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  test_folders().push_back(dir);
  return dir;
}

bool adapter_built() { return fs::exists(kBin + "/pfc-liggghts") && fs::exists(kBin + "/pfc-stokes-fluid"); }

// The settling sphere of cases/dem_stokes_settling (README.md there).
constexpr double kRhoP = 3000, kRhoF = 10, kMu = 1e-4, kG = 9.81, kD = 100e-6;
double stokes_terminal_velocity() { return (kRhoP - kRhoF) * kG * kD * kD / (18 * kMu); }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// `text` with `from` replaced by `to` (which must occur).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "'" << from << "' is not in the script";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

// The case's own script, the reference for all variants below.
std::string case_script() { return read_text(kCase / "in.liggghts"); }
std::string implicit_script() { return replaced(case_script(), "couple/cfd/force\n", "couple/cfd/force/implicit\n"); }

struct CaseSpec {
  CaseSpec(std::string name_, std::string script_, std::string coupling_ = "explicit")
      : name(std::move(name_)), script(std::move(script_)), coupling(std::move(coupling_)) {}
  std::string name;
  std::string script;  // text of in.liggghts
  std::string coupling;
  double window = 1e-3, end = 0.15, dem_dt = 1e-5;
  double timeout = 20;
  std::string fluid_args;  // extra arguments of pfc-stokes-fluid, YAML flow items
  std::string dem_args;    // extra arguments of pfc-liggghts, YAML flow items
  bool fluid_first = false;
  std::string transport = "zmq";
};

fs::path write_case(const CaseSpec& c) {
  const fs::path dir = fresh_folder(c.name);
  std::ofstream(dir / "in.liggghts") << c.script;
  const bool implicit = c.coupling == "implicit";
  const std::string fluid_fields = implicit ? "[particle_forces, particle_drag_implicit]" : "[particle_forces]";
  char numbers[256];
  std::snprintf(numbers, sizeof numbers, "  window: %.17g\n  end: %.17g\n", c.window, c.end);
  std::ofstream out(dir / "case.yaml");
  out << "pfc_case: 1\nname: dem-" << c.name << "\ntime:\n"
      << numbers << "transport:\n  type: " << c.transport << "\n  timeout: " << c.timeout << "\n  connect_timeout: 60\n"
      << "scheme:\n  order: " << (c.fluid_first ? "[fluid, dem]" : "[dem, fluid]") << "\n"
      << "trace:\n  enabled: true\n"
      << "participants:\n"
      << "  - name: dem\n    role: dem\n    executable: " << kBin << "/pfc-liggghts\n"
      << "    args: [--script, in.liggghts, --coupling, " << c.coupling << (c.dem_args.empty() ? "" : ", " + c.dem_args)
      << "]\n"
      << "    dt: " << c.dem_dt << "\n    offers: [particle_state]\n    needs: " << fluid_fields << "\n"
      << "  - name: fluid\n    role: fluid\n    executable: " << kBin << "/pfc-stokes-fluid\n"
      << "    args: [--rho, \"" << kRhoF << "\", --mu, \"" << kMu << "\", --gravity, \"0,0,-" << kG
      << "\", --coupling, " << c.coupling << (c.fluid_args.empty() ? "" : ", " + c.fluid_args) << "]\n"
      << "    dt: " << c.window << "\n    offers: " << fluid_fields << "\n    needs: [particle_state]\n";
  return dir;
}

struct RunResult {
  int exit_code = -1;
  std::string output;
  double seconds = 0;
};

RunResult run_command(const std::string& command, const fs::path& output_file) {
  RunResult r;
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system((command + " > " + output_file.string() + " 2>&1").c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_text(output_file);
  return r;
}

RunResult run_pfc(const fs::path& dir) {
  // `timeout`: a hanging run fails the test instead of blocking the suite.
  return run_command("timeout 300 " + kBin + "/pfc run --no-progress " + (dir / "case.yaml").string(), dir / "pfc.out");
}

std::string log_of(const fs::path& dir, const std::string& participant) {
  return read_text(dir / "run" / "logs" / (participant + ".log"));
}

// Every particle_state the DEM sent, in order: rows of 9 values.
std::vector<std::vector<double>> states_in_trace(const fs::path& dir) {
  pfc::trace::TraceReader trace((dir / "trace.h5").string());
  const auto& fields = trace.metadata().fields;
  std::vector<std::vector<double>> states;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto& h = trace.header(i);
    if (h.kind != MessageKind::data || fields.at(h.field) != "particle_state") continue;
    EXPECT_EQ(h.rank, 2);
    EXPECT_EQ(h.shape[1], 9u);
    const auto bytes = trace.payload(i);
    std::vector<double> values(bytes.size() / sizeof(double));
    if (!values.empty()) std::memcpy(values.data(), bytes.data(), bytes.size());
    states.push_back(std::move(values));
  }
  return states;
}

// Runs a settling case and returns the sphere's last particle_state row (from the trace):
// tag, x, y, z, vx, vy, vz, radius, density.
std::vector<double> settled_state(const CaseSpec& spec, double& seconds) {
  const auto dir = write_case(spec);
  const auto r = run_pfc(dir);
  seconds = r.seconds;
  EXPECT_EQ(r.exit_code, 0) << r.output << "\n" << log_of(dir, "dem");
  const auto states = states_in_trace(dir);
  const auto windows = static_cast<std::size_t>(std::llround(spec.end / spec.window));
  EXPECT_EQ(states.size(), windows);
  if (states.empty() || states.back().size() != 9) {
    ADD_FAILURE() << "no state of one particle in the last window";
    return std::vector<double>(9, NAN);
  }
  const auto& last = states.back();
  EXPECT_EQ(last[0], 1.0) << "tag";
  EXPECT_DOUBLE_EQ(last[7], kD / 2) << "radius";
  EXPECT_DOUBLE_EQ(last[8], kRhoP) << "density";
  return last;
}

// The sphere's vz at the end, in a fluid at rest (it falls straight down).
double settled_velocity(const CaseSpec& spec, double& seconds) {
  const auto last = settled_state(spec, seconds);
  EXPECT_DOUBLE_EQ(last[1], 0.0);
  EXPECT_DOUBLE_EQ(last[4], 0.0);
  return last[6];
}

// The pfc-liggghts command for a script written into a fresh folder; no coupler.
RunResult run_adapter_alone(const std::string& name, const std::string& script, const std::string& args) {
  const fs::path dir = fresh_folder(name);
  std::ofstream(dir / "in.liggghts") << script;
  return run_command(
      "cd " + dir.string() + " && env -u PFC_PARTICIPANT " + kBin + "/pfc-liggghts --script in.liggghts " + args,
      dir / "out.txt");
}

// Particle counts the fluid logged, one per window.
std::vector<int> counts_in_fluid_log(const std::string& log) {
  std::vector<int> n;
  const std::regex line(R"(window (\d+): N = (\d+))");
  for (auto it = std::sregex_iterator(log.begin(), log.end(), line); it != std::sregex_iterator(); ++it) {
    EXPECT_EQ(std::stoul((*it)[1]), n.size()) << "one line per window, in order";
    n.push_back(std::stoi((*it)[2]));
  }
  return n;
}

// Keeps the folders of a failed test for inspection, removes those of a passed one.
class DemAdapterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!adapter_built()) GTEST_SKIP() << "pfc-liggghts is not built (LIGGGHTS not found)";
  }
  void TearDown() override {
    for (const auto& dir : test_folders()) {
      std::error_code ec;
      if (!HasFailure())
        fs::remove_all(dir, ec);
      else
        std::printf("[ kept     ] %s\n", dir.c_str());
    }
    test_folders().clear();
  }
};

}  // namespace

class DemAdapterScript : public DemAdapterTest {};
class DemAdapterRun : public DemAdapterTest {};

// ---------------------------------------------------------------------------
// The script is checked before LIGGGHTS starts: each missing piece is named with
// the script and the exact line to add.

TEST_F(DemAdapterScript, CaseScriptPassesTheChecks) {
  const auto r = run_adapter_alone("check-ok", case_script(), "--check");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("in.liggghts is ready for coupling (explicit): DEM timestep 1e-05 s, 1 particles"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, MissingAtomModifyMapArrayIsNamedWithTheLineToAdd) {
  const std::string script =
      replaced(case_script(),
               "atom_modify     map array            # required by pfc-liggghts: data are exchanged by "
               "particle tag\n",
               "");
  const auto r = run_adapter_alone("no-map", script, "");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the LIGGGHTS script in.liggghts cannot be coupled as it is (1 problem)"), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("in.liggghts: `atom_modify map array` is missing: add the line `atom_modify map array` "
                          "before line 12 (`create_box 1 domain`)"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("LIGGGHTS ("), std::string::npos) << "LIGGGHTS must not have started:\n" << r.output;
}

TEST_F(DemAdapterScript, AtomMapHashIsToBeChangedToArray) {
  const auto r = run_adapter_alone("map-hash", replaced(case_script(), "map array ", "map hash  "), "");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts:6: `atom_modify map hash` selects another atom map: change it to "
                          "`atom_modify map array`"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, MissingCoupleCfdFixIsNamedWithTheLineToAdd) {
  const auto r = run_adapter_alone(
      "no-couple", replaced(case_script(), "fix             cfd all couple/cfd couple_every 100 mpi\n", ""), "");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts: no `fix ... couple/cfd couple_every N mpi` is present: add the line `fix cfd "
                          "all couple/cfd couple_every 100 mpi` after line 13 (`create_box 1 domain`), before any run"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, CoupleCfdThroughFilesIsToBeChangedToMpi) {
  const auto r = run_adapter_alone("couple-file",
                                   replaced(case_script(), "couple_every 100 mpi", "couple_every 100 file 1 ../"), "");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts:36: `fix cfd all couple/cfd couple_every 100 file 1 ../` must exchange through "
                          "the library: change it to `fix cfd all couple/cfd couple_every 100 mpi`"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, MissingExplicitForceFixIsNamedWithTheLineToAdd) {
  const auto r =
      run_adapter_alone("no-force", replaced(case_script(), "fix             cfd_force all couple/cfd/force\n", ""),
                        "--coupling explicit");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts: no `fix ... couple/cfd/force` is present (needed by --coupling explicit): add "
                          "the line `fix cfd_force all couple/cfd/force` after line 36 (`fix cfd all couple/cfd "
                          "couple_every 100 mpi`)"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, MissingImplicitForceFixIsNamedWithTheLineToAdd) {
  const auto r =
      run_adapter_alone("no-implicit", replaced(case_script(), "fix             cfd_force all couple/cfd/force\n", ""),
                        "--coupling implicit");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts: no `fix ... couple/cfd/force/implicit` is present (needed by --coupling "
                          "implicit): add the line `fix cfd_force all couple/cfd/force/implicit` after line 36"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, ForceFixOfTheOtherCouplingModeIsNamed) {
  auto r = run_adapter_alone("explicit-fix-implicit-run", case_script(), "--coupling implicit");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts:37: `fix cfd_force all couple/cfd/force` applies explicit forces only, but the "
                          "participant runs with --coupling implicit: replace the line with `fix cfd_force all "
                          "couple/cfd/force/implicit`"),
            std::string::npos)
      << r.output;
  r = run_adapter_alone("implicit-fix-explicit-run", implicit_script(), "--coupling explicit");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("in.liggghts:37: `fix cfd_force all couple/cfd/force/implicit` applies implicit drag, but "
                          "the participant runs with --coupling explicit"),
            std::string::npos)
      << r.output;
}

TEST_F(DemAdapterScript, EveryProblemIsListedAtOnce) {
  std::string script = case_script();
  script = replaced(script, "atom_modify     map array", "#");
  script = replaced(script, "fix             cfd all couple/cfd couple_every 100 mpi\n", "");
  script = replaced(script, "fix             cfd_force all couple/cfd/force\n", "");
  const auto r = run_adapter_alone("three", script, "");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("(3 problems)"), std::string::npos) << r.output;
}

// Through `pfc run`, the message reaches the coupler's own output.
TEST_F(DemAdapterScript, ProblemIsReportedByTheCouplerNamingTheParticipant) {
  CaseSpec spec{"script-via-pfc", replaced(case_script(), "atom_modify     map array", "#")};
  spec.end = 0.01;
  const auto dir = write_case(spec);
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 20);
  EXPECT_NE(r.output.find("participant 'dem' reported an error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("`atom_modify map array` is missing: add the line `atom_modify map array`"),
            std::string::npos)
      << r.output;
}

// ---------------------------------------------------------------------------
// Checks made with LIGGGHTS running, before the first window.

TEST_F(DemAdapterRun, TimestepThatDoesNotFillTheWindowIsRefusedBeforeTheFirstWindow) {
  CaseSpec spec{"dt", replaced(case_script(), "timestep        1.0e-5", "timestep        2.0e-5")};
  spec.end = 0.01;
  const auto dir = write_case(spec);
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'dem' reported an error at sync point 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("the LIGGGHTS script in.liggghts sets the DEM timestep 2e-05 s, and 100 steps of it"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("make 0.002 s, not the coupling window 0.001 s: set `timestep 1e-05` in in.liggghts, or "
                          "dt: 2e-05 for participant 'dem'"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(states_in_trace(dir).size(), 0u) << "no window may have run";
}

TEST_F(DemAdapterRun, LiggghtsErrorInTheScriptIsReportedWithItsMessage) {
  // Error::all (exit) ...
  CaseSpec spec{"liggghts-error", replaced(case_script(), "gravity 9.81 vector", "gravity 9.81 vectr")};
  spec.end = 0.01;
  auto r = run_pfc(write_case(spec));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'dem' reported an error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("LIGGGHTS stopped with an error while running the script in.liggghts: ERROR: Illegal fix "
                          "gravity command"),
            std::string::npos)
      << r.output;
  // ... and Error::one (MPI_Abort), whose message is on LIGGGHTS' screen only.
  spec.name = "liggghts-abort";
  spec.script = replaced(case_script(), "create_box      1 domain", "read_data       no-such-file.data");
  r = run_pfc(write_case(spec));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'dem' reported an error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ERROR on proc 0: Cannot open file no-such-file.data"), std::string::npos) << r.output;
}

// ---------------------------------------------------------------------------
// A 100 um sphere (rho_p 3000) settling from rest in a fluid of rho 10, mu 1e-4
// reaches v_t = (rho_p - rho_f) g d^2 / (18 mu) after ~9 relaxation times.

TEST_F(DemAdapterRun, SettlingSphereReachesStokesVelocityExplicit1msWindows) {
  CaseSpec spec{"explicit", case_script()};
  spec.window = 1e-3;  // 100 DEM steps of 1e-5 s
  spec.end = 0.15;
  double seconds = 0;
  const double vz = settled_velocity(spec, seconds);
  const double vt = stokes_terminal_velocity();
  std::printf(
      "[ measured ] explicit, 1 ms windows: vz(0.15 s) = %.9g m/s, v_t = %.9g m/s, error %.3g %%, %.2f s wall\n", vz,
      -vt, 100 * std::abs(-vz - vt) / vt, seconds);
  EXPECT_NEAR(-vz, vt, 1e-3 * vt);
}

// Implicit coupling in a moving fluid: the sphere's velocity relaxes to u_f + v_t, with
// u_f different in each component, so a uf column of particle_drag_implicit read into
// the wrong component, or Ksl and uf swapped, moves the sphere elsewhere.
TEST_F(DemAdapterRun, SettlingSphereReachesStokesVelocityImplicit4msWindows) {
  CaseSpec spec{"implicit", implicit_script(), "implicit"};
  spec.window = 4e-3;  // 400 DEM steps of 1e-5 s: a quarter of the relaxation time
  spec.end = 0.152;    // 38 windows, 9 relaxation times
  // At most 1.5 mm sideways in 0.15 s, also with the components swapped: the sphere
  // stays inside the 4 mm wide box, and a swap shows as a wrong velocity.
  const double u_f[3] = {0.002, -0.004, 0.01};
  spec.fluid_args = "--fluid-velocity, \"0.002,-0.004,0.01\"";
  double seconds = 0;
  const auto last = settled_state(spec, seconds);
  const double vt = stokes_terminal_velocity();
  const double expected[3] = {u_f[0], u_f[1], u_f[2] - vt};
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(last[4 + c], expected[c], 1e-3 * vt) << "velocity component "
                                                     << "xyz"[c] << " (u_f + v_t)";
  std::printf(
      "[ measured ] implicit, 4 ms windows, u_f = (%g, %g, %g): v(0.152 s) = (%.9g, %.9g, %.9g) m/s, "
      "expected (%.9g, %.9g, %.9g), largest error %.3g %% of v_t, %.2f s wall\n",
      u_f[0], u_f[1], u_f[2], last[4], last[5], last[6], expected[0], expected[1], expected[2],
      100 *
          std::max(
              {std::abs(last[4] - expected[0]), std::abs(last[5] - expected[1]), std::abs(last[6] - expected[2])}) /
          vt,
      seconds);
}

TEST_F(DemAdapterRun, FluidFirstInTheWindowGivesTheSameTerminalVelocity) {
  CaseSpec spec{"fluid-first", case_script()};
  spec.fluid_first = true;  // window 0: no state yet, the fluid sends [0, 3]
  double seconds = 0;
  const double vz = settled_velocity(spec, seconds);
  EXPECT_NEAR(-vz, stokes_terminal_velocity(), 1e-3 * stokes_terminal_velocity());
}

// One MPMD mpirun job instead of ZeroMQ: LIGGGHTS runs on MPI_COMM_SELF.
TEST_F(DemAdapterRun, SettlingSphereOverTheMpiTransport) {
  CaseSpec spec{"mpi", case_script()};
  spec.transport = "mpi";
  double seconds = 0;
  const double vz = settled_velocity(spec, seconds);
  EXPECT_NEAR(-vz, stokes_terminal_velocity(), 1e-3 * stokes_terminal_velocity());
}

// LIGGGHTS' error stop (MPI_Finalize + exit) before connecting must not leave the
// MPI job waiting for this process forever.
TEST_F(DemAdapterRun, LiggghtsErrorOverTheMpiTransportEndsTheJobWithItsMessage) {
  CaseSpec spec{"mpi-error", replaced(case_script(), "gravity 9.81 vector", "gravity 9.81 vectr")};
  spec.transport = "mpi";
  spec.end = 0.01;
  const auto r = run_pfc(write_case(spec));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 30);
  EXPECT_NE(r.output.find("participant 'dem' reported an error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ERROR: Illegal fix gravity command"), std::string::npos) << r.output;
}

// ---------------------------------------------------------------------------
// Particles appear and leave: none at the start, 5 inserted one per 5 ms from
// t = 10 ms (fix insert/rate/region), each leaving the box through its floor
// (LIGGGHTS deletes it) about 50 ms later.

std::string inserting_script() {
  std::string s = case_script();
  s = replaced(s, "region          domain block -0.002 0.002 -0.002 0.002 0.0 0.05 units box",
               "region          domain block -0.002 0.002 -0.002 0.002 0.0 0.006 units box");
  s = replaced(s,
               "create_atoms    1 single 0.0 0.0 0.045 units box\n"
               "set             atom 1 diameter 1.0e-4 density 3000\n",
               "fix             pts all particletemplate/sphere 15485863 atom_type 1 volume_limit 1e-16 density "
               "constant 3000 radius constant 5.0e-5\n"
               "fix             pdd all particledistribution/discrete 32452843 1 pts 1.0\n"
               "region          inlet block -0.0015 0.0015 -0.0015 0.0015 0.0045 0.0055 units box\n"
               "fix             ins all insert/rate/region seed 49979687 distributiontemplate pdd nparticles 5 &\n"
               "                particlerate 200 insert_every 500 start 1000 overlapcheck yes &\n"
               "                vel constant 0.0 0.0 0.0 region inlet ntry_mc 1000\n");
  return s;
}

TEST_F(DemAdapterRun, ParticlesInsertedFromZeroAndLeavingTheBoxAreFollowedByTag) {
  CaseSpec spec{"insert", inserting_script()};
  spec.end = 0.12;
  spec.dem_args = "--lost-particles, warn";  // they leave the box: counted, not a plain success
  const auto dir = write_case(spec);
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 4) << r.output << log_of(dir, "dem");
  EXPECT_NE(r.output.find("finished: 120 windows"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("dem: particles at the start 0, inserted 5, removed on request 0, lost 5, at the end 0"),
            std::string::npos)
      << r.output;

  const auto n = counts_in_fluid_log(log_of(dir, "fluid"));
  ASSERT_EQ(n.size(), 120u) << log_of(dir, "fluid");
  std::string sequence;
  for (int k : n) sequence += std::to_string(k);
  // None until the first insertion at step 1000 (t = 10 ms, end of window 9),
  // then one more every 5 windows up to 5, then they leave, down to none.
  EXPECT_EQ(n.front(), 0) << sequence;
  for (int k = 0; k < 9; ++k) EXPECT_EQ(n[k], 0) << "window " << k << ": " << sequence;
  EXPECT_EQ(n[9], 1) << sequence;
  EXPECT_EQ(*std::max_element(n.begin(), n.end()), 5) << sequence;
  EXPECT_EQ(n.back(), 0) << sequence;
  const auto peak = std::max_element(n.begin(), n.end()) - n.begin();
  for (std::size_t k = 1; k < n.size(); ++k) {
    if (static_cast<long>(k) <= peak)
      EXPECT_GE(n[k], n[k - 1]) << "inserting, window " << k << ": " << sequence;
    else
      EXPECT_LE(n[k], n[k - 1]) << "leaving, window " << k << ": " << sequence;
  }

  // The states in the trace: tags 1..5, each row a live particle, rows by tag.
  const auto states = states_in_trace(dir);
  ASSERT_EQ(states.size(), 120u);
  std::set<double> tags;
  for (std::size_t k = 0; k < states.size(); ++k) {
    const auto& s = states[k];
    ASSERT_EQ(s.size(), 9u * n[k]) << "window " << k << ": the fluid logged what the DEM sent";
    for (std::size_t row = 0; row < s.size() / 9; ++row) {
      tags.insert(s[row * 9]);
      EXPECT_DOUBLE_EQ(s[row * 9 + 7], 5e-5) << "radius, window " << k;
      EXPECT_DOUBLE_EQ(s[row * 9 + 8], 3000) << "density, window " << k;
      EXPECT_LE(s[row * 9 + 6], 0.0) << "falling, window " << k;
      if (row > 0) {
        EXPECT_LT(s[(row - 1) * 9], s[row * 9]) << "rows in tag order";
      }
    }
  }
  EXPECT_EQ(tags, (std::set<double>{1, 2, 3, 4, 5}));
  // The first particle settles with drag: slower than free fall over 50 ms (0.25 m/s).
  const std::string dem = log_of(dir, "dem");
  EXPECT_NE(dem.find("0 particles at the end (max tag 0)"), std::string::npos) << dem;
}

// ---------------------------------------------------------------------------
// Invalid values stop the run naming participant, field, sync point and tag.

TEST_F(DemAdapterRun, NaNForceFromTheFluidStopsTheRunNamingFieldSyncPointAndTag) {
  CaseSpec spec{"nan", case_script()};
  spec.end = 0.02;
  spec.fluid_args = "--bad-value-at-window, \"5\", --bad-value, nan";
  const auto dir = write_case(spec);
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'dem' reported an error at sync point 6"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("field particle_forces received at sync point 6 (t = 0.006 s, produced in window 5) holds "
                          "NaN in fz of particle tag 1"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(states_in_trace(dir).size(), 6u) << "windows 0..5 completed";
}

TEST_F(DemAdapterRun, DivergedParticleIsCaughtBeforeItsStateIsSent) {
  // An infinite velocity; neighbour lists are rebuilt rarely so that LIGGGHTS
  // keeps the particle (instead of deleting it as lost) until the state is gathered.
  std::string script =
      replaced(case_script(), "neigh_modify    delay 0", "neigh_modify    delay 0 every 1000 check no");
  script = replaced(script, "fix             integr all nve/sphere\n",
                    "fix             integr all nve/sphere\nvariable        huge equal -exp(1000)\n"
                    "velocity        all set 0.0 0.0 v_huge\n");
  CaseSpec spec{"diverged", implicit_script()};
  spec.script = replaced(script, "couple/cfd/force\n", "couple/cfd/force/implicit\n");
  spec.coupling = "implicit";
  spec.end = 0.01;
  const auto r = run_pfc(write_case(spec));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'dem' reported an error at sync point 0"), std::string::npos) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(particle_state to send at sync point 0 \(t = 0 s\) holds )"
                                                     R"((NaN|Inf) in (z|vz) of particle tag 1)")))
      << r.output;
}

// ---------------------------------------------------------------------------
// A window that takes longer than the coupler's silence timeout: the DEM steps
// run in chunks with a heartbeat in between.

// A slow script: tiny neighbour bins in a large box, rebuilt every step (some ms a step).
std::string slow_script() {
  std::string s =
      replaced(case_script(), "block -0.002 0.002 -0.002 0.002 0.0 0.05", "block -0.005 0.005 -0.005 0.005 0.0 0.05");
  s = replaced(s, "neighbor        1.0e-3 bin", "neighbor        1.0e-4 bin");
  return replaced(s, "neigh_modify    delay 0", "neigh_modify    delay 0 every 1 check no");
}

TEST_F(DemAdapterRun, HeartbeatsKeepAWindowLongerThanTheTimeoutAlive) {
  CaseSpec spec{"heartbeat", slow_script()};
  spec.window = 8e-3;  // one window of 800 slow DEM steps
  spec.end = 8e-3;
  spec.timeout = 0.5;
  const auto dir = write_case(spec);
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output << log_of(dir, "dem");
  const std::string dem = log_of(dir, "dem");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(dem, m,
                                std::regex(R"(1 windows, 800 DEM steps, .*; ([0-9.]+) s in all: ([0-9.]+) s )"
                                           R"(in LIGGGHTS runs \((\d+) of them\))")))
      << dem;
  const double liggghts_seconds = std::stod(m[2]);
  const int runs = std::stoi(m[3]);
  std::printf("[ measured ] a window of 800 slow DEM steps: %.2f s in LIGGGHTS, in %d runs (timeout 0.5 s)\n",
              liggghts_seconds, runs);
  EXPECT_GT(liggghts_seconds, 2 * spec.timeout) << "the window must outlast the timeout for this test to mean anything";
  EXPECT_GT(runs, 2) << "the window ran in several chunks";
}

// The control: the same window in one run (no heartbeat in between) is stopped.
TEST_F(DemAdapterRun, WindowWithoutHeartbeatIsStoppedByTheCouplersTimeout) {
  CaseSpec spec{"no-heartbeat", slow_script()};
  spec.window = 8e-3;
  spec.end = 8e-3;
  spec.timeout = 0.5;
  const auto dir = write_case(spec);
  std::string text = read_text(dir / "case.yaml");
  text = replaced(text, "--coupling, explicit]\n", "--coupling, explicit, --chunk-seconds, \"1000\"]\n");
  std::ofstream(dir / "case.yaml") << text;
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'dem' sent nothing in 0.5 s at sync point 0"), std::string::npos) << r.output;
}
