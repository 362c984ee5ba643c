#pragma once
// Participants as child processes of `pfc run` (the ZeroMQ launch): started
// with their environment (PFC_*), working folder and log file, watched for an
// early death, and stopped when the run ends or fails.
#include <sys/types.h>

#include <optional>
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"

namespace pfc::transport {

class ChildProcesses {
 public:
  ChildProcesses() = default;
  ~ChildProcesses();  // stops whatever still runs
  ChildProcesses(const ChildProcesses&) = delete;
  ChildProcesses& operator=(const ChildProcesses&) = delete;

  // Starts one participant; its stdout and stderr go to `log_file`. The child dies
  // with its parent (PR_SET_PDEATHSIG), so a crashed coupler leaves no orphans.
  void start(const ParticipantConfig& participant, const std::vector<std::pair<std::string, std::string>>& env,
             const std::string& log_file);

  // Has participant i ended? Returns how ("exited with code 3", "was killed by
  // signal 9 (SIGKILL)"), once known; std::nullopt while it runs.
  std::optional<std::string> ended(int i);
  int exit_code(int i) const;  // after it ended: code, or 128+signal
  const std::string& log_file(int i) const { return children_.at(i).log; }
  std::string log_tail(int i, int lines) const;

  // Waits up to `grace` seconds for all to end by themselves, then SIGTERM, then SIGKILL.
  void stop_all(double grace_seconds);

 private:
  struct Child {
    std::string name;
    pid_t pid = -1;
    bool done = false;
    int status = 0;
    std::string log;
  };
  std::vector<Child> children_;
};

}  // namespace pfc::transport
