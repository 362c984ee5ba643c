// pfc-dummy: a test participant ("solver dummy") in the fluid, dem or body role.
// It writes known arrays (dummy_data.hpp) for every field it offers, checks
// bitwise every array it receives, and can be told to misbehave (die, hang,
// report an error) at a given window so the coupler's failure handling is tested.
//
// It is also the template for a new backend: connect with pfc::client::Participant,
// loop over next_window(), read what you need, advance your solver by
// window.substeps steps (calling heartbeat()), write what you offer.
#include <fmt/format.h>
#include <signal.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <memory>
#include <thread>

#include "dummy_data.hpp"
#include "pfc/client/participant.hpp"
#include "pfc/core/case_config.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pfc-dummy: test participant exchanging known arrays"};
  std::uint64_t elements = 1000;
  double compute_ms = 0;
  std::int64_t die_at = -1, hang_at = -1, fail_at = -1;
  std::string role;
  std::vector<std::string> offers, needs;
  bool offers_set = false, needs_set = false;
  app.add_option("--elements", elements, "doubles per array");
  app.add_option("--compute-ms", compute_ms, "simulated computing time per window [ms]");
  app.add_option("--die-at-window", die_at, "kill itself (SIGKILL) when window K starts");
  app.add_option("--hang-at-window", hang_at, "stop answering (no heartbeat) when window K starts");
  app.add_option("--fail-at-window", fail_at, "report an error to the coupler when window K starts");
  app.add_option("--role", role, "role (default: from the case file)");
  auto* o = app.add_option("--offers", offers, "fields written (default: from the case file)")->delimiter(',');
  auto* n = app.add_option("--needs", needs, "fields read (default: from the case file)")->delimiter(',');
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pfc::exit_code::of_command_line(app, e);
  }
  offers_set = o->count() > 0;
  needs_set = n->count() > 0;

  // Failures are reported to the coupler from the handlers below, once connected.
  std::unique_ptr<pfc::client::Participant> participant;
  const auto report = [&](const std::string& message) {
    try {
      if (participant) participant->fail(message);  // sends nothing if the coupler stopped the run
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pfc-dummy: could not report this to the coupler: %s\n", e.what());
    }
  };
  try {
    auto options = pfc::client::ConnectOptions::from_environment();
    // A real backend knows what it offers and needs; the dummy takes it from the case file.
    if (!options.case_file.empty() && (role.empty() || !offers_set || !needs_set)) {
      const std::string bin = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
      const pfc::CaseConfig config = pfc::load_case(options.case_file, {{"pfc_bin", bin}});
      if (const auto* me = config.find_participant(options.participant)) {
        if (role.empty()) role = me->role;
        if (!offers_set) offers = me->offers;
        if (!needs_set) needs = me->needs;
      }
    }
    participant = std::make_unique<pfc::client::Participant>(role, offers, needs, options);
    const std::string& me = participant->name();
    std::fprintf(stdout, "pfc-dummy '%s' (%s): connected, %zu offers, %zu needs, %llu elements\n", me.c_str(),
                 role.c_str(), offers.size(), needs.size(), static_cast<unsigned long long>(elements));

    std::vector<double> out(elements), expected(elements);
    std::uint64_t windows = 0, arrays_checked = 0, mismatches = 0, missing = 0;
    pfc::client::Window w;
    while (participant->next_window(w)) {
      const auto k = static_cast<std::int64_t>(w.index);
      if (k == die_at) ::raise(SIGKILL);
      if (k == hang_at) std::this_thread::sleep_for(std::chrono::hours(1));
      if (k == fail_at) {
        participant->fail(fmt::format("told to fail at window {} (--fail-at-window)", k));
        return pfc::exit_code::kUserError;
      }
      for (const auto& field : needs) {
        if (!participant->has(field)) {
          ++missing;  // normal in window 0 for fields produced later in the window
          continue;
        }
        const auto view = participant->read(field);
        pfc::dummy::fill(field, view.header->sync_point, expected);
        if (view.count() != elements || std::memcmp(view.bytes, expected.data(), elements * sizeof(double)) != 0) {
          ++mismatches;
          std::fprintf(stderr, "pfc-dummy '%s': field %s of window %llu differs from what was sent\n", me.c_str(),
                       field.c_str(), static_cast<unsigned long long>(view.header->sync_point));
        }
        if (view.header->sync_point + 1 < w.index) ++mismatches;  // stale: older than the previous window
        ++arrays_checked;
      }
      // "Compute": substeps with a heartbeat each, as a real solver would.
      for (int s = 0; s < w.substeps; ++s) {
        if (compute_ms > 0)
          std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(compute_ms / w.substeps));
        participant->heartbeat();
      }
      for (const auto& field : offers) {
        pfc::dummy::fill(field, w.index, out);
        participant->write(field, out.data(), out.size());
      }
      participant->finish_window();
      ++windows;
    }
    std::fprintf(stdout, "pfc-dummy '%s': %llu windows, %llu arrays checked, %llu mismatches, %llu not yet available\n",
                 me.c_str(), static_cast<unsigned long long>(windows), static_cast<unsigned long long>(arrays_checked),
                 static_cast<unsigned long long>(mismatches), static_cast<unsigned long long>(missing));
    // A received array that differs from what was sent is pfc's fault: the transport's.
    return mismatches == 0 ? pfc::exit_code::kSuccess : pfc::exit_code::kInternalError;
  } catch (const pfc::client::RunStopped& e) {
    std::fprintf(stderr, "pfc-dummy: %s\n", e.what());
    return pfc::exit_code::kRunStopped;
  } catch (const pfc::UserError& e) {
    std::fprintf(stderr, "pfc-dummy: %s\n", e.what());
    report(e.what());
    return pfc::exit_code::kUserError;
  } catch (const std::exception& e) {
    // A bug, or a malformed message (pfc::client::MalformedMessage, already reported).
    std::fprintf(stderr, "pfc-dummy: internal error: %s\n", e.what());
    report(fmt::format("internal error: {}", e.what()));
    return pfc::exit_code::kInternalError;
  }
}
