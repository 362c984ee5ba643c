#include "pfc/coupler/run_case.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>

#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/coupler/coupler.hpp"
#include "pfc/coupler/end_reports.hpp"
#include "pfc/coupler/progress_display.hpp"
#include "pfc/coupler/scene.hpp"
#include "pfc/trace/trace_writer.hpp"
#include "pfc/transport/launch.hpp"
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
  std::printf("pfc: run '%s' finished: %llu windows (t = %.6g s) in %.2f s wall, %.1f windows/s\n", config.name.c_str(),
              static_cast<unsigned long long>(s.windows), config.end_time, s.wall_seconds,
              s.wall_seconds > 0 ? double(s.windows) / s.wall_seconds : 0.0);
  std::printf("     %llu messages, %.1f MB of field data exchanged between participants (%.1f MB/s)\n",
              static_cast<unsigned long long>(s.messages), double(s.bytes_exchanged) / 1e6,
              s.wall_seconds > 0 ? double(s.bytes_exchanged) / 1e6 / s.wall_seconds : 0.0);
  for (const auto& f : config.fields)
    std::printf("     field %-20s %s -> %zu consumer(s): %.1f MB sent\n", f.name.c_str(), f.producer.c_str(),
                f.consumers.size(), double(s.bytes_per_field[f.id]) / 1e6);
  std::printf("     %s\n", scene_line(describe_scene(config)).c_str());
  if (config.trace.enabled)
    std::printf("     trace: %s (list it with: pfc trace %s)\n", config.trace.file.c_str(), config.trace.file.c_str());
  std::printf("     logs:  %s/logs/\n", run_directory(config).c_str());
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
        throw UserError(
            fmt::format("participant '{}': setup command '{}' failed (status {}) in {}; its output is in {}", p.name,
                        cmd, status, p.working_directory, log));
    }
  }
}

// The coupler in this process: the trace, the progress display, the summary
// or the failure. True when the run went to its end; `warnings`: how many its
// participants reported (end_reports.hpp).
bool run_coupler(const CaseConfig& config, const RunOptions& options, transport::HubTransport& hub,
                 const transport::ProcessWatch& watch, const std::atomic<int>* stop_signal, int& warnings) {
  auto trace = open_trace(config);
  ProgressDisplay display(stdout, options.progress);
  Coupler coupler(config, hub, trace.get(), watch, [&](const Progress& pr) { display.update(pr); });
  if (stop_signal) coupler.stop_on(stop_signal);
  try {
    const RunSummary summary = coupler.run();
    display.finish();
    trace.reset();
    print_summary(config, summary);
    warnings = print_end_reports(config, summary);
    return true;
  } catch (const UserError& e) {
    display.finish();
    std::fprintf(stderr, "pfc: run '%s' failed: %s\n", config.name.c_str(), e.what());
    trace.reset();
    if (config.trace.enabled)
      std::fprintf(stderr, "  the trace up to the last completed window is in %s\n", config.trace.file.c_str());
    return false;
  }
}

}  // namespace

std::string run_directory(const CaseConfig& config) { return (fs::path(config.directory) / "run").string(); }

int run_case(const CaseConfig& config, const RunOptions& options) {
  fs::create_directories(fs::path(run_directory(config)) / "logs");
  std::printf("pfc: %s\n", scene_line(describe_scene(config)).c_str());
  run_setup(config);
  int warnings = 0;
  const transport::LaunchRequest request{config,
                                         run_directory(config),
                                         options.pfc_executable,
                                         options.progress,
                                         {{"PFC_TRANSPORT", config.transport.type},
                                          {"PFC_CASE", config.path},
                                          {"PFC_TIMEOUT", fmt::format("{}", config.transport.timeout)}},
                                         [&](const std::string& name) { return log_path(config, name); },
                                         [&](transport::HubTransport& hub, const transport::ProcessWatch& watch) {
                                           return run_coupler(config, options, hub, watch, nullptr, warnings);
                                         }};
  const auto& factory = transport::find_transport(config.transport.type);
  if (!factory.launch)
    throw UserError(
        fmt::format("transport '{}' of {} does not start runs itself: start `pfc serve {}` and the "
                    "participants as its documentation says",
                    factory.name, config.path, config.path));
  const int status = factory.launch(request);
  // A run that went to its end with warnings is not a plain success (with a
  // launch that runs the coupler elsewhere, `pfc serve` gave that code itself).
  return status == exit_code::kSuccess && warnings > 0 ? exit_code::kFinishedWithWarnings : status;
}

// The coupler as one program of a job its transport started (`pfc serve CASE`).
int serve_case(const CaseConfig& config, const RunOptions& options) {
  transport::HubOptions hub_options{config.transport, participant_names(config), run_directory(config),
                                    config.trace.enabled, config.path};
  auto hub = transport::find_transport(config.transport.type).make_hub(hub_options);
  // A job launcher stops the job with SIGTERM when one of its processes ended:
  // the coupler then still records what has arrived and flushes the trace.
  static std::atomic<int> stop_signal{0};
  std::signal(SIGTERM, [](int signal) { stop_signal = signal; });
  int warnings = 0;
  if (!run_coupler(config, options, *hub, {}, &stop_signal, warnings)) return exit_code::kRunStopped;
  return warnings > 0 ? exit_code::kFinishedWithWarnings : exit_code::kSuccess;
}

}  // namespace pfc::coupler
