#include "pfc/transport/child_processes.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <fstream>
#include <thread>

#include "pfc/core/user_error.hpp"

namespace pfc::transport {

ChildProcesses::~ChildProcesses() { stop_all(0.5); }

void ChildProcesses::start(const ParticipantConfig& p, const std::vector<std::pair<std::string, std::string>>& env,
                           const std::string& log_file) {
  const int log = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw UserError(fmt::format("cannot create the log file {}: {}", log_file, std::strerror(errno)));
  std::vector<std::string> argv_s{p.executable};
  argv_s.insert(argv_s.end(), p.args.begin(), p.args.end());
  std::vector<char*> argv;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw UserError(fmt::format("cannot start participant '{}': fork: {}", p.name, std::strerror(errno)));
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);
    ::dup2(log, 1);
    ::dup2(log, 2);
    if (::chdir(p.working_directory.c_str()) != 0) {
      dprintf(2, "pfc: cannot enter working directory %s: %s\n", p.working_directory.c_str(), std::strerror(errno));
      ::_exit(127);
    }
    for (const auto& [k, v] : env) ::setenv(k.c_str(), v.c_str(), 1);
    ::execv(p.executable.c_str(), argv.data());
    dprintf(2, "pfc: cannot execute %s: %s\n", p.executable.c_str(), std::strerror(errno));
    ::_exit(127);
  }
  ::close(log);
  children_.push_back({p.name, pid, false, 0, log_file});
}

std::optional<std::string> ChildProcesses::ended(int i) {
  Child& c = children_.at(i);
  if (!c.done) {
    int status = 0;
    if (::waitpid(c.pid, &status, WNOHANG) != c.pid) return std::nullopt;
    c.done = true;
    c.status = status;
  }
  if (WIFSIGNALED(c.status)) {
    const int sig = WTERMSIG(c.status);
    // A solver killed by SIGFPE (OpenFOAM traps floating-point exceptions) has
    // nearly always diverged: say so, since the signal's name alone does not.
    const char* why = sig == SIGFPE ? ", a floating-point exception: its solution has most likely diverged" : "";
    return fmt::format("(pid {}) was killed by signal {} ({}{})", c.pid, sig,
                       sigabbrev_np(sig) ? sigabbrev_np(sig) : "?", why);
  }
  return fmt::format("(pid {}) exited with code {}", c.pid, WEXITSTATUS(c.status));
}

int ChildProcesses::exit_code(int i) const {
  const Child& c = children_.at(i);
  if (WIFSIGNALED(c.status)) return 128 + WTERMSIG(c.status);
  return WEXITSTATUS(c.status);
}

std::string ChildProcesses::log_tail(int i, int lines) const {
  std::ifstream in(children_.at(i).log);
  std::deque<std::string> last;
  for (std::string line; std::getline(in, line);) {
    last.push_back(line);
    if (static_cast<int>(last.size()) > lines) last.pop_front();
  }
  std::string out;
  for (const auto& l : last) out += "    | " + l + "\n";
  return out;
}

void ChildProcesses::stop_all(double grace_seconds) {
  using namespace std::chrono;
  auto all_done = [&] {
    bool done = true;
    for (std::size_t i = 0; i < children_.size(); ++i) done = ended(static_cast<int>(i)).has_value() && done;
    return done;
  };
  auto wait_for = [&](double seconds) {
    const auto until = steady_clock::now() + duration<double>(seconds);
    while (!all_done() && steady_clock::now() < until) std::this_thread::sleep_for(milliseconds(20));
    return all_done();
  };
  if (wait_for(grace_seconds)) return;
  for (auto& c : children_)
    if (!c.done) ::kill(c.pid, SIGTERM);
  if (wait_for(2.0)) return;
  for (auto& c : children_)
    if (!c.done) ::kill(c.pid, SIGKILL);
  wait_for(2.0);
}

}  // namespace pfc::transport
