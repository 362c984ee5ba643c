// pfc-rigidbody through `pfc run`: the four runs of cases/body_wall_impact and
// its check (Hertz contact time and overlap, restitution, oblique sliding
// impact against analytic results), and an input error that stops the run
// before its first window with the message of the body's input file.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

namespace fs = std::filesystem;

namespace {

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// A fresh copy of cases/body_wall_impact without run output.
fs::path copy_case(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-body-wall-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::copy(fs::path(PFC_SOURCE_DIR) / "cases" / "body_wall_impact", dir, fs::copy_options::recursive);
  fs::remove_all(dir / "run");
  return dir;
}

struct Outcome {
  int exit_code = -1;
  std::string output;
};

Outcome shell(const std::string& command, const fs::path& out) {
  const int status = std::system((command + " > " + out.string() + " 2>&1").c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out)};
}

Outcome pfc_run(const fs::path& case_file) {
  return shell(std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + case_file.string(),
               case_file.parent_path() / (case_file.stem().string() + ".out"));
}

TEST(RigidbodyCases, BodyWallImpactMatchesHertzRestitutionAndSlidingImpact) {
  const fs::path dir = copy_case("check");
  for (const char* c : {"case.yaml", "case_e05.yaml", "case_e09.yaml", "case_oblique.yaml"}) {
    const Outcome r = pfc_run(dir / c);
    ASSERT_EQ(r.exit_code, 0) << c << ":\n" << r.output;
  }
  const Outcome check = shell("python3 " + (dir / "check").string(), dir / "check.out");
  std::printf("%s", check.output.c_str());
  EXPECT_EQ(check.exit_code, 0) << check.output;
  // Four runs, each a result line per quantity, all passing.
  const std::regex pass("-> PASS");
  EXPECT_EQ(std::distance(std::sregex_iterator(check.output.begin(), check.output.end(), pass), std::sregex_iterator()),
            8)
      << check.output;
  fs::remove_all(dir);
}

TEST(RigidbodyCases, TheCheckFailsOnAMissingOrShortTrajectory) {
  const fs::path dir = copy_case("short");
  Outcome check = shell("python3 " + (dir / "check").string() + " elastic", dir / "check.out");
  EXPECT_NE(check.exit_code, 0);
  EXPECT_NE(check.output.find("does not exist"), std::string::npos) << check.output;
  // A run that ends early (end time shortened after the run) is refused.
  ASSERT_EQ(pfc_run(dir / "case.yaml").exit_code, 0);
  std::string text = read_file(dir / "case.yaml");
  text = std::regex_replace(text, std::regex(R"(end: [0-9.eE+-]+)"), "end: 4.0e-3");
  std::ofstream(dir / "case.yaml") << text;
  check = shell("python3 " + (dir / "check").string() + " elastic", dir / "check.out");
  EXPECT_NE(check.exit_code, 0);
  EXPECT_NE(check.output.find("did not finish"), std::string::npos) << check.output;
  fs::remove_all(dir);
}

TEST(RigidbodyCases, AnInputErrorStopsTheRunBeforeItsFirstWindow) {
  const fs::path dir = copy_case("bad");
  std::string text = read_file(dir / "body_elastic.yaml");
  text = std::regex_replace(text, std::regex(R"(position: \[0, 0, 0.10002\])"), "position: [0, 0, 0.09]");
  std::ofstream(dir / "body_elastic.yaml") << text;
  const Outcome r = pfc_run(dir / "case.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("intersects wall 'floor' at t = 0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("body_elastic.yaml"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "run" / "trajectory_elastic.csv"));
  fs::remove_all(dir);
}

TEST(RigidbodyCases, StandaloneGivesTheTrajectoryOfTheRunThroughPfc) {
  const fs::path dir = copy_case("standalone");
  ASSERT_EQ(pfc_run(dir / "case_oblique.yaml").exit_code, 0);
  const std::string coupled = read_file(dir / "run" / "trajectory_oblique.csv");
  const Outcome alone = shell(std::string(PFC_BIN_DIR) + "/pfc-rigidbody --input " +
                                  (dir / "body_oblique.yaml").string() + " --standalone --end 2.0e-3 --dt 1.0e-4",
                              dir / "standalone.out");
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  EXPECT_EQ(read_file(dir / "run" / "trajectory_oblique.csv"), coupled);
  EXPECT_GT(coupled.size(), 1000u);
  // An input error alone: exit code 2 (pfc/core/exit_codes.hpp) and the message.
  const Outcome bad = shell(std::string(PFC_BIN_DIR) + "/pfc-rigidbody --input " + (dir / "nothing.yaml").string() +
                                " --standalone --end 1 --dt 1",
                            dir / "bad.out");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("nothing.yaml: cannot read the body input file"), std::string::npos) << bad.output;
  fs::remove_all(dir);
}

}  // namespace
