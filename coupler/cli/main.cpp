// pfc: the command line of the particle-fluid coupler.
//   pfc run CASE      start the coupler and the participants, show progress
//   pfc check CASE    validate the case file only (--dry-run: print the schedule)
//   pfc trace FILE    list what a trace holds
//   pfc serve CASE    the coupler alone, as the first application of an MPI job (started by `pfc run`)
#include <fmt/format.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>

#include "pfc/core/case_config.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/coupler/run_case.hpp"
#include "pfc/scheduler/coupling_scheme.hpp"
#include "pfc/trace/trace_reader.hpp"

namespace {

std::string self_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("pfc") : p.string();
}

pfc::CaseConfig load(const std::string& path) {
  const std::string bin = std::filesystem::path(self_executable()).parent_path().string();
  return pfc::load_case(path, {{"pfc_bin", bin}});
}

void print_schedule(const pfc::CaseConfig& config, std::uint64_t windows) {
  const auto scheme = pfc::scheduler::make_coupling_scheme(config);
  std::vector<pfc::scheduler::SyncPoint> sps;
  for (std::uint64_t k = 0; k < std::min<std::uint64_t>(windows, config.num_windows); ++k)
    sps.push_back(scheme->sync_point(k));
  std::printf("case '%s' (%s): %lld windows of %.6g s to t = %.6g s, scheme %s, transport %s\n", config.name.c_str(),
              config.path.c_str(), static_cast<long long>(config.num_windows), config.window, config.end_time,
              scheme->name().c_str(), config.transport.type.c_str());
  std::printf("%s", pfc::scheduler::describe(config, sps).c_str());
  if (static_cast<std::int64_t>(windows) < config.num_windows)
    std::printf("... (%lld more windows, the same pattern)\n",
                static_cast<long long>(config.num_windows) - static_cast<long long>(windows));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pfc: couples OpenFOAM, LIGGGHTS and a rigid-body solver as separate programs"};
  app.require_subcommand(1);

  std::string case_file, trace_file;
  bool no_progress = false, dry_run = false;
  std::uint64_t dry_windows = 3;

  auto* run = app.add_subcommand("run", "start the coupler and every participant of a case");
  run->add_option("case", case_file, "case file (YAML)")->required();
  run->add_flag("--no-progress", no_progress, "no progress display");
  run->add_flag("--dry-run", dry_run, "print the schedule of the first windows and start nothing");
  run->add_option("--windows", dry_windows, "windows shown by --dry-run");

  auto* check = app.add_subcommand("check", "validate a case file and start nothing");
  check->add_option("case", case_file, "case file (YAML)")->required();
  check->add_flag("--dry-run", dry_run, "also print the schedule of the first windows");
  check->add_option("--windows", dry_windows, "windows shown by --dry-run");

  auto* trace = app.add_subcommand("trace", "list what a trace file holds");
  trace->add_option("file", trace_file, "trace file (HDF5)")->required();

  auto* serve = app.add_subcommand("serve", "the coupler alone, inside an MPI job started by `pfc run`");
  serve->add_option("case", case_file, "case file (YAML)")->required();
  serve->add_flag("--no-progress", no_progress, "no progress display");
  serve->group("");  // internal: hidden from --help

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pfc::exit_code::of_command_line(app, e);
  }
  try {
    if (*trace) {
      pfc::trace::TraceReader reader(trace_file);
      std::printf("%s", reader.summary().c_str());
      return pfc::exit_code::kSuccess;
    }
    const pfc::CaseConfig config = load(case_file);
    pfc::coupler::RunOptions options;
    options.progress = !no_progress;
    options.pfc_executable = self_executable();
    if (*check) {
      std::printf("pfc: %s is valid: %zu participants, %zu fields, %lld windows\n", config.path.c_str(),
                  config.participants.size(), config.fields.size(), static_cast<long long>(config.num_windows));
      if (dry_run) print_schedule(config, dry_windows);
      return pfc::exit_code::kSuccess;
    }
    if (*run && dry_run) {
      print_schedule(config, dry_windows);
      return pfc::exit_code::kSuccess;
    }
    // kSuccess, or kRunStopped when the run failed (over MPI: mpirun's own
    // exit code, non-zero then).
    if (*serve) return pfc::coupler::serve_case(config, options);
    return pfc::coupler::run_case(config, options);
  } catch (const pfc::UserError& e) {
    std::fprintf(stderr, "pfc: %s\n", e.what());
    return pfc::exit_code::kUserError;
  } catch (const std::exception& e) {
    // Not a user error: a bug or a library failing underneath (the children and
    // the trace are closed by their destructors on the way here).
    std::fprintf(stderr, "pfc: internal error: %s; please report it with the run's logs\n", e.what());
    return pfc::exit_code::kInternalError;
  }
}
