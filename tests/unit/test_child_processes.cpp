// pfc run's participants as child processes (core/transport/child_processes.cpp):
// how a participant's end is described to the user.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "pfc/transport/child_processes.hpp"

namespace fs = std::filesystem;

namespace {

// Starts /bin/sh -c `script` as participant 'fluid' and returns how it ended.
std::string end_of(const std::string& script) {
  const fs::path dir = fs::temp_directory_path() / "pfc-test-child-processes";
  fs::create_directories(dir);
  pfc::ParticipantConfig p;
  p.name = "fluid";
  p.executable = "/bin/sh";
  p.args = {"-c", script};
  p.working_directory = dir.string();
  pfc::transport::ChildProcesses children;
  children.start(p, {}, (dir / "fluid.log").string());
  for (int i = 0; i < 1000; ++i) {
    if (auto how = children.ended(0)) return *how;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "still running after 10 s";
}

}  // namespace

TEST(ChildProcesses, AnExitCodeIsNamed) { EXPECT_NE(end_of("exit 3").find("exited with code 3"), std::string::npos); }

TEST(ChildProcesses, AFloatingPointExceptionIsNamedAsALikelyDivergence) {
  const std::string how = end_of("kill -FPE $$");
  EXPECT_NE(how.find("was killed by signal 8 (FPE, a floating-point exception: its solution has most likely "
                     "diverged)"),
            std::string::npos)
      << how;
}

TEST(ChildProcesses, AnyOtherSignalIsNamedAlone) {
  EXPECT_NE(end_of("kill -KILL $$").find("was killed by signal 9 (KILL)"), std::string::npos);
}
