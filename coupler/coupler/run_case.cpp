#include "pfc/coupler/run_case.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <chrono>
#include <memory>
#include <optional>
#include <regex>
#include <sstream>
#include <thread>

#include "pfc/coupler/child_processes.hpp"
#include "pfc/coupler/coupler.hpp"
#include "pfc/coupler/end_reports.hpp"
#include "pfc/coupler/progress_display.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/trace/trace_writer.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace fs = std::filesystem;

namespace pfc::coupler {
namespace {

std::vector<std::string> participant_names(const CaseConfig& config) {
  std::vector<std::string> names;
  for (const auto& p : config.participants) names.push_back(p.name);
  return names;
}

std::unique_ptr<trace::TraceWriter> open_trace(const CaseConfig& config) {
  if (!config.trace.enabled) return nullptr;
  trace::TraceMetadata meta;
  meta.case_name = config.name;
  meta.case_hash = config.hash;
  std::ifstream in(config.path);
  meta.case_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  meta.participants = participant_names(config);
  for (const auto& f : config.fields) meta.fields.push_back(f.name);
  meta.window = config.window;
  return std::make_unique<trace::TraceWriter>(config.trace.file, meta);
}

void print_summary(const CaseConfig& config, const RunSummary& s) {
  std::printf("pfc: run '%s' finished: %llu windows (t = %.6g s) in %.2f s wall, %.1f windows/s\n",
              config.name.c_str(), static_cast<unsigned long long>(s.windows), config.end_time, s.wall_seconds,
              s.wall_seconds > 0 ? double(s.windows) / s.wall_seconds : 0.0);
  std::printf("     %llu messages, %.1f MB of field data exchanged between participants (%.1f MB/s)\n", static_cast<unsigned long long>(s.messages),
              double(s.bytes_forwarded) / 1e6, s.wall_seconds > 0 ? double(s.bytes_forwarded) / 1e6 / s.wall_seconds : 0.0);
  for (const auto& f : config.fields)
    std::printf("     field %-20s %s -> %zu consumer(s): %.1f MB sent\n", f.name.c_str(), f.producer.c_str(),
                f.consumers.size(), double(s.bytes_per_field[f.id]) / 1e6);
  if (config.trace.enabled) std::printf("     trace: %s (list it with: pfc trace %s)\n", config.trace.file.c_str(),
                                        config.trace.file.c_str());
  std::printf("     logs:  %s/logs/\n", run_directory(config).c_str());
}

std::vector<std::pair<std::string, std::string>> participant_environment(const CaseConfig& config,
                                                                        const ParticipantConfig& p,
                                                                        const std::string& transport,
                                                                        const std::string& endpoint) {
  std::vector<std::pair<std::string, std::string>> env{{"PFC_PARTICIPANT", p.name},
                                                       {"PFC_TRANSPORT", transport},
                                                       {"PFC_ENDPOINT", endpoint},
                                                       {"PFC_CASE", config.path},
                                                       {"PFC_TIMEOUT", fmt::format("{}", config.transport.timeout)}};
  env.insert(env.end(), p.env.begin(), p.env.end());
  return env;
}

std::string log_path(const CaseConfig& config, const std::string& name) {
  return (fs::path(run_directory(config)) / "logs" / (name + ".log")).string();
}

// Each participant's setup commands (e.g. blockMesh), in its folder with its
// environment, before anything starts; output to its log.
void run_setup(const CaseConfig& config) {
  for (const auto& p : config.participants) {
    if (p.setup.empty()) continue;
    const std::string log = log_path(config, p.name) + ".setup";
    std::ofstream(log, std::ios::trunc).close();
    for (const auto& cmd : p.setup) {
      std::string exports;
      for (const auto& [k, v] : p.env) exports += "export " + k + "='" + v + "'; ";
      const std::string line = "cd '" + p.working_directory + "' && { " + exports + cmd + " ; } >> '" + log + "' 2>&1";
      std::printf("pfc: setup of '%s': %s\n", p.name.c_str(), cmd.c_str());
      std::fflush(stdout);
      const int status = std::system(line.c_str());
      if (status != 0)
        throw UserError(fmt::format("participant '{}': setup command '{}' failed (status {}) in {}; its output is in {}",
                                    p.name, cmd, status, p.working_directory, log));
    }
  }
}

// A ZeroMQ run: the coupler in this process, the participants as children.
int run_zmq(const CaseConfig& config, const RunOptions& options) {
  char ipc_template[] = "/tmp/pfc-XXXXXX";  // short: ipc paths are limited to ~100 characters
  const char* ipc_dir = ::mkdtemp(ipc_template);
  if (!ipc_dir) throw UserError("cannot create a folder in /tmp for the ipc sockets");
  struct RemoveDir {
    std::string path;
    ~RemoveDir() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  } remove_ipc{ipc_dir};

  transport::HubOptions hub_options{config.transport, participant_names(config), ipc_dir, config.trace.enabled};
  auto hub = transport::find_transport(config.transport.type).make_hub(hub_options);
  auto trace = open_trace(config);

  ChildProcesses children;
  for (const auto& p : config.participants)
    children.start(p, participant_environment(config, p, "zmq", hub->endpoint()), log_path(config, p.name));

  ProgressDisplay display(stdout, options.progress);
  Coupler coupler(config, *hub, trace.get(), [&](int i) { return children.ended(i); },
                  [&](const Progress& pr) { display.update(pr); });
  try {
    const RunSummary summary = coupler.run();
    display.finish();
    children.stop_all(10.0);
    int status = 0;
    for (std::size_t i = 0; i < config.participants.size(); ++i) {
      const int code = children.exit_code(static_cast<int>(i));
      if (code != 0) {
        std::fprintf(stderr, "pfc: participant '%s' exited with code %d after the run; its log %s ends with:\n%s",
                     config.participants[i].name.c_str(), code, children.log_file(static_cast<int>(i)).c_str(),
                     children.log_tail(static_cast<int>(i), 10).c_str());
        status = 1;
      }
    }
    trace.reset();
    print_summary(config, summary);
    if (print_end_reports(config, summary) > 0 && status == 0) status = kFinishedWithWarnings;
    return status;
  } catch (const UserError& e) {
    display.finish();
    std::fprintf(stderr, "pfc: run '%s' failed: %s\n", config.name.c_str(), e.what());
    children.stop_all(3.0);
    for (std::size_t i = 0; i < config.participants.size(); ++i) {
      const std::string tail = children.log_tail(static_cast<int>(i), 6);
      if (!tail.empty())
        std::fprintf(stderr, "  %s (log %s):\n%s", config.participants[i].name.c_str(),
                     children.log_file(static_cast<int>(i)).c_str(), tail.c_str());
    }
    trace.reset();
    if (config.trace.enabled) std::fprintf(stderr, "  the trace up to the last completed window is in %s\n", config.trace.file.c_str());
    return 1;
  }
}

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

// An MPI run: one MPMD job; this process only waits for mpirun.
int run_mpi(const CaseConfig& config, const RunOptions& options) {
  std::vector<std::string> cmd{"mpirun"};
  if (::geteuid() == 0) cmd.push_back("--allow-run-as-root");
  // More ranks than cores is normal here (coupler + participants on 2 cores); idle
  // ranks must yield the core to the one computing.
  for (const char* a : {"--oversubscribe", "--bind-to", "none", "--mca", "mpi_yield_when_idle", "1"}) cmd.push_back(a);
  cmd.insert(cmd.end(), config.transport.mpirun_args.begin(), config.transport.mpirun_args.end());
  // Open MPI applies -x to the application context it stands in: repeat it in each.
  // kMpiStartedDirVariable: each participant marks there that it reached MPI_Init,
  // so that the coupler can name one that did not (core/transport/mpi_job_watch.hpp).
  const fs::path started = fs::path(run_directory(config)) / "mpi-started";
  fs::remove_all(started);
  fs::create_directories(started);
  // kMpiCouplerFailedVariable: the coupler creates this file when the run failed;
  // the job then gets transport.timeout to end before pfc stops it.
  const fs::path coupler_failed = fs::path(run_directory(config)) / "mpi-coupler-failed";
  fs::remove(coupler_failed);
  const std::vector<std::string> env{"-x", "PFC_TRANSPORT=mpi", "-x", "PFC_CASE=" + config.path, "-x",
                                     fmt::format("PFC_TIMEOUT={}", config.transport.timeout), "-x",
                                     std::string(transport::kMpiStartedDirVariable) + "=" + started.string(), "-x",
                                     std::string(transport::kMpiCouplerFailedVariable) + "=" + coupler_failed.string()};
  cmd.insert(cmd.end(), env.begin(), env.end());
  cmd.insert(cmd.end(), {"-np", "1", options.pfc_executable, "serve", config.path});
  if (!options.progress) cmd.push_back("--no-progress");
  for (const auto& p : config.participants) {
    // Each participant's output goes to its log; its name reaches it through env.
    cmd.push_back(":");
    cmd.insert(cmd.end(), env.begin(), env.end());
    for (const auto& [k, v] : p.env) cmd.insert(cmd.end(), {"-x", k + "=" + v});
    cmd.insert(cmd.end(), {"-np", "1", "-wdir", p.working_directory, "/bin/sh", "-c",
                           "log=$1; shift; exec \"$@\" >\"$log\" 2>&1", "sh", log_path(config, p.name), "env",
                           "PFC_PARTICIPANT=" + p.name, p.executable});
    cmd.insert(cmd.end(), p.args.begin(), p.args.end());
  }
  std::vector<char*> argv;
  for (auto& a : cmd) argv.push_back(a.data());
  argv.push_back(nullptr);
  // mpirun's own messages (and the coupler's stderr) go to a log that is read
  // back below to name the participant behind a failed rank.
  const std::string mpirun_log = (fs::path(run_directory(config)) / "logs" / "mpirun.log").string();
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
  // pfc serve's own verdict on a run that went to its end: it printed why.
  if (code != 0 && !(code == kFinishedWithWarnings && !stopped)) {
    std::ifstream in(mpirun_log);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "%s", text.c_str());
    std::fprintf(stderr, "pfc: the MPI job of run '%s' failed (mpirun exit code %d)\n", config.name.c_str(), code);
    // With one process per application, world rank r is the coupler (0) or participant r-1.
    std::smatch m;
    if (std::regex_search(text, m, std::regex(R"(process rank (\d+) with PID \d+ on node \S+ exited on signal (\d+))")) ||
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
    if (config.trace.enabled)
      std::fprintf(stderr, "  the trace up to the last completed window is in %s\n", config.trace.file.c_str());
    for (const auto& p : config.participants) {
      std::ifstream in(log_path(config, p.name));
      std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (!text.empty())
        std::fprintf(stderr, "  %s (log %s) ends with:\n    %s\n", p.name.c_str(), log_path(config, p.name).c_str(),
                     text.substr(text.size() > 600 ? text.size() - 600 : 0).c_str());
    }
  }
  return code;
}

}  // namespace

std::string run_directory(const CaseConfig& config) { return (fs::path(config.directory) / "run").string(); }

int run_case(const CaseConfig& config, const RunOptions& options) {
  fs::create_directories(fs::path(run_directory(config)) / "logs");
  run_setup(config);
  if (config.transport.type == "mpi") return run_mpi(config, options);
  return run_zmq(config, options);
}

int serve_case(const CaseConfig& config, const RunOptions& options) {
  transport::HubOptions hub_options{config.transport, participant_names(config), run_directory(config),
                                    config.trace.enabled, config.path};
  auto hub = transport::find_transport(config.transport.type).make_hub(hub_options);
  auto trace = open_trace(config);
  ProgressDisplay display(stdout, options.progress);
  Coupler coupler(config, *hub, trace.get(), {}, [&](const Progress& pr) { display.update(pr); });
  // mpirun stops the job with SIGTERM when a process ended: the coupler then
  // still records what has arrived and flushes the trace.
  static std::atomic<int> stop_signal{0};
  std::signal(SIGTERM, [](int signal) { stop_signal = signal; });
  coupler.stop_on(&stop_signal);
  try {
    const RunSummary summary = coupler.run();
    display.finish();
    trace.reset();
    print_summary(config, summary);
    return print_end_reports(config, summary) > 0 ? kFinishedWithWarnings : 0;
  } catch (const UserError& e) {
    display.finish();
    std::fprintf(stderr, "pfc: run '%s' failed: %s\n", config.name.c_str(), e.what());
    trace.reset();
    return 1;
  }
}

}  // namespace pfc::coupler
