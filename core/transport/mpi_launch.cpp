// How `pfc run` starts an MPI run: one MPMD `mpirun` job whose first
// application is `pfc serve CASE` (the coupler) and the others the
// participants (application i+1 is participant i); this process waits for
// mpirun, bounds the job's end after a failure (mpi_job_watch.hpp) and names
// the program behind a failed rank from mpirun's messages.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "mpi_job_watch.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/transport/launch.hpp"
#include "pfc/transport/mpi_settings.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace fs = std::filesystem;

namespace pfc::transport {
namespace {

// SIGKILL to mpirun's children (the programs of a job on this host) and to
// mpirun, which cannot then wait for them.
void kill_process_and_children(pid_t parent) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');  // the command may hold spaces and parentheses
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 1));
    std::string state;
    long ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) ::kill(static_cast<pid_t>(std::stol(name)), SIGKILL);
  }
  ::kill(parent, SIGKILL);
}

}  // namespace

int launch_mpi(const LaunchRequest& request) {
  const CaseConfig& config = request.config;
  std::vector<std::string> cmd{"mpirun"};
  if (::geteuid() == 0) cmd.push_back("--allow-run-as-root");
  // More ranks than cores is normal here (coupler + participants on 2 cores); idle
  // ranks must yield the core to the one computing.
  for (const char* a : {"--oversubscribe", "--bind-to", "none", "--mca", "mpi_yield_when_idle", "1"}) cmd.push_back(a);
  const auto& mpirun_args = settings_of<MpiSettings>(config.transport).mpirun_args;
  cmd.insert(cmd.end(), mpirun_args.begin(), mpirun_args.end());
  // Open MPI applies -x to the application context it stands in: repeat it in each.
  // kMpiStartedDirVariable: each participant marks there that it reached MPI_Init,
  // so that the coupler can name one that did not (core/transport/mpi_job_watch.hpp).
  const fs::path started = fs::path(request.run_directory) / "mpi-started";
  fs::remove_all(started);
  fs::create_directories(started);
  // kMpiCouplerFailedVariable: the coupler creates this file when the run failed;
  // the job then gets transport.timeout to end before pfc stops it.
  const fs::path coupler_failed = fs::path(request.run_directory) / "mpi-coupler-failed";
  fs::remove(coupler_failed);
  std::vector<std::string> env;
  for (const auto& [k, v] : request.environment) env.insert(env.end(), {"-x", k + "=" + v});
  env.insert(env.end(), {"-x", std::string(kMpiStartedDirVariable) + "=" + started.string(), "-x",
                         std::string(kMpiCouplerFailedVariable) + "=" + coupler_failed.string()});
  cmd.insert(cmd.end(), env.begin(), env.end());
  cmd.insert(cmd.end(), {"-np", "1", request.pfc_executable, "serve", config.path});
  if (!request.progress) cmd.push_back("--no-progress");
  for (const auto& p : config.participants) {
    // Each participant's output goes to its log; its name reaches it through env.
    cmd.push_back(":");
    cmd.insert(cmd.end(), env.begin(), env.end());
    for (const auto& [k, v] : p.env) cmd.insert(cmd.end(), {"-x", k + "=" + v});
    cmd.insert(cmd.end(),
               {"-np", "1", "-wdir", p.working_directory, "/bin/sh", "-c", "log=$1; shift; exec \"$@\" >\"$log\" 2>&1",
                "sh", request.log_file(p.name), "env", "PFC_PARTICIPANT=" + p.name, p.executable});
    cmd.insert(cmd.end(), p.args.begin(), p.args.end());
  }
  std::vector<char*> argv;
  for (auto& a : cmd) argv.push_back(a.data());
  argv.push_back(nullptr);
  // mpirun's own messages (and the coupler's stderr) go to a log that is read
  // back below to name the participant behind a failed rank.
  const std::string mpirun_log = (fs::path(request.run_directory) / "logs" / "mpirun.log").string();
  const pid_t pid = ::fork();
  if (pid < 0) throw UserError("cannot start mpirun: fork failed");
  if (pid == 0) {
    const int log = ::open(mpirun_log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (log >= 0) ::dup2(log, 2);
    ::execvp("mpirun", argv.data());
    std::fprintf(stderr, "pfc: cannot execute mpirun (Debian: openmpi-bin): %s\n", std::strerror(errno));
    ::_exit(127);
  }
  // Once the coupler has failed, the job gets transport.timeout to end
  // (core/transport/mpi_job_watch.hpp); then it is stopped.
  int status = 0;
  std::optional<std::chrono::steady_clock::time_point> failed_at;  // when the coupler's marker appeared
  bool stopped = false;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (!failed_at && fs::exists(coupler_failed)) failed_at = std::chrono::steady_clock::now();
    if (failed_at && !stopped &&
        std::chrono::steady_clock::now() - *failed_at > std::chrono::duration<double>(config.transport.timeout)) {
      kill_process_and_children(pid);
      stopped = true;
    }
  }
  const int code = stopped ? 1 : WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  if (stopped)
    std::fprintf(stderr,
                 "pfc: the run had failed, but the MPI job was still running %g s later (a participant that does "
                 "not finish, or mpirun itself stuck); pfc stopped it (transport.timeout in %s)\n",
                 config.transport.timeout, config.path.c_str());
  // pfc serve's verdict on a run that went to its end with warnings: its summary said why.
  const bool with_warnings = code == exit_code::kFinishedWithWarnings && !stopped;
  if (code != 0 && !with_warnings) {
    std::ifstream in(mpirun_log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "%s", text.c_str());
    std::fprintf(stderr, "pfc: the MPI job of run '%s' failed (mpirun exit code %d)\n", config.name.c_str(), code);
    // With one process per application, world rank r is the coupler (0) or participant r-1.
    std::smatch m;
    if (std::regex_search(text, m,
                          std::regex(R"(process rank (\d+) with PID \d+ on node \S+ exited on signal (\d+))")) ||
        std::regex_search(text, m, std::regex(R"(Process name: \[\[\d+,\d+\],(\d+)\]\s+Exit code:\s+(\d+))"))) {
      const int rank = std::stoi(m[1]);
      const bool signal = m.str(0).find("signal") != std::string::npos;
      const std::string who = rank == 0 ? std::string("the coupler (pfc serve)")
                              : rank <= static_cast<int>(config.participants.size())
                                  ? "participant '" + config.participants[rank - 1].name + "'"
                                  : "rank " + std::to_string(rank);
      std::fprintf(stderr, "pfc: %s %s %s first; mpirun then stopped the whole job\n", who.c_str(),
                   signal ? "was killed by signal" : "exited with code", m.str(2).c_str());
    }
    for (const auto& p : config.participants) {
      std::ifstream in(request.log_file(p.name));
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (!text.empty())
        std::fprintf(stderr, "  %s (log %s) ends with:\n    %s\n", p.name.c_str(), request.log_file(p.name).c_str(),
                     text.substr(text.size() > 600 ? text.size() - 600 : 0).c_str());
    }
  }
  // mpirun's own code says only that some program failed; pfc's messages above say which.
  if (with_warnings) return exit_code::kFinishedWithWarnings;
  return code == 0 ? exit_code::kSuccess : exit_code::kRunStopped;
}

}  // namespace pfc::transport
