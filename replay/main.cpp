// pfc-replay: plays one participant of a recorded run from its trace. In every
// window it sends exactly the data that participant sent in the recorded run
// (same fields, shapes and bytes), so the other programs of the case can be run,
// debugged or timed against a recording instead of the real solver. It compares
// what it receives with what the trace recorded, which tells whether the others
// still produce the recorded answers when fed the recorded data.
//
// In a case file it takes the place of the participant it plays (same name, role,
// offers and needs, same window):
//   - name: fluid
//     role: fluid
//     executable: ${pfc_bin}/pfc-replay
//     args: [--trace, recorded/trace.h5]
//     ...
// Arguments: pfc-replay --help; replay/README.md.
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>

#include "pfc/client/participant.hpp"
#include "pfc/core/case_config.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "received_comparison.hpp"
#include "recorded_run.hpp"

namespace fs = std::filesystem;
using pfc::UserError;

namespace {

// Role, offers and needs of this participant from the case file the coupler runs.
const pfc::ParticipantConfig& me_in_case(const pfc::CaseConfig& config, const std::string& name) {
  const auto* me = config.find_participant(name);
  if (!me) throw UserError(fmt::format("the case file {} has no participant '{}'", config.path, name));
  return *me;
}

// Before connecting: the recording must hold what the case asks this participant to send.
void check_recording_fits(const pfc::replay::RecordedRun& run, const pfc::CaseConfig& config,
                          const pfc::ParticipantConfig& me) {
  const auto sent = run.fields_sent();
  for (const auto& field : me.offers)
    if (std::find(sent.begin(), sent.end(), field) == sent.end())
      throw UserError(fmt::format(
          "participant '{}' offers '{}' in {}, but in the trace {} participant '{}' never sent it (it sent [{}]): "
          "pfc-replay can only send what was recorded; give the participant that sent it with --participant, or "
          "remove '{}' from the offers",
          me.name, field, config.path, run.trace_file(), run.participant(), fmt::join(sent, ", "), field));
  if (std::abs(config.window - run.window()) > 1e-12 * run.window())
    throw UserError(
        fmt::format("the case file {} has time.window {:.9g} s, the trace {} was recorded with {:.9g} s: "
                    "set time.window: {:.9g} in {}",
                    config.path, config.window, run.trace_file(), run.window(), run.window(), config.path));
  if (static_cast<std::uint64_t>(config.num_windows) > run.windows())
    throw UserError(fmt::format(
        "the case file {} runs {} windows, but the trace {} holds {} complete windows of participant '{}': set "
        "time.end to at most {:.9g} in {}",
        config.path, config.num_windows, run.trace_file(), run.windows(), run.participant(),
        static_cast<double>(run.windows()) * run.window(), config.path));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pfc-replay: plays one participant of a recorded run from its trace (the data it sent, window by window) and "
      "compares what it receives with the recording"};
  std::string trace_file, played, comparison_file;
  bool require_identical = false;
  app.add_option("--trace", trace_file, "the trace of the recorded run (trace.file of its case)")->required();
  app.add_option("--participant", played,
                 "the participant of the recorded run whose data to send (default: this participant's own name)");
  app.add_option("--comparison", comparison_file,
                 "CSV with one row per array received: window, field, bitwise equal, largest |difference|");
  app.add_flag("--require-identical", require_identical,
               "stop the run at the first array received that is not bitwise equal to the recording");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pfc::exit_code::of_command_line(app, e);
  }

  std::unique_ptr<pfc::client::Participant> participant;
  std::optional<pfc::client::ConnectOptions> options;
  pfc::ParticipantConfig me;  // from the case file, once read
  try {
    options = pfc::client::ConnectOptions::from_environment();
    if (options->case_file.empty())
      throw UserError(
          "PFC_CASE is not set: pfc-replay takes its role, offers and needs from the case file; start it "
          "with `pfc run CASE`");
    if (played.empty()) played = options->participant;
    const std::string bin = fs::read_symlink("/proc/self/exe").parent_path().string();
    const pfc::CaseConfig config = pfc::load_case(options->case_file, {{"pfc_bin", bin}});
    me = me_in_case(config, options->participant);

    const pfc::replay::RecordedRun run(trace_file, played);
    check_recording_fits(run, config, me);
    pfc::replay::ReceivedComparison comparison(comparison_file);
    // The first window's data is read before connecting; each next one right after
    // the ack, while the others compute: the reads stay off the critical path.
    std::vector<pfc::replay::RecordedMessage> to_send = run.sent_in(0);

    participant = std::make_unique<pfc::client::Participant>(me.role, me.offers, me.needs, *options);
    std::printf("pfc-replay '%s': playing participant '%s' of %s (%llu windows recorded)\n",
                participant->name().c_str(), played.c_str(), trace_file.c_str(),
                static_cast<unsigned long long>(run.windows()));
    std::fflush(stdout);
    const std::set<std::string> offered(me.offers.begin(), me.offers.end());
    std::map<std::string, std::uint64_t> compared;      // field -> window of the last array compared
    std::vector<pfc::replay::RecordedMessage> pending;  // received in this window, to compare
    std::uint64_t windows = 0, sent = 0;
    pfc::client::Window w;
    while (participant->next_window(w)) {
      if (w.index != windows) to_send = run.sent_in(w.index);  // not the expected next one: read it now
      for (const auto& m : to_send) {
        if (!offered.count(m.field)) continue;  // recorded, but not part of this case
        participant->write(m.field, m.header.element_type,
                           std::vector<std::uint64_t>(m.header.shape.begin(), m.header.shape.begin() + m.header.rank),
                           m.payload.data());
        ++sent;
      }
      // Copies of what arrived for this window (a memcpy), compared with the trace
      // after the ack, while the others compute: off the critical path.
      pending.clear();
      for (const auto& field : me.needs) {
        if (!participant->has(field)) continue;
        const auto view = participant->read(field);
        const auto last = compared.find(field);
        if (last != compared.end() && last->second == view.header->sync_point) continue;  // seen last window
        compared[field] = view.header->sync_point;
        pending.push_back(
            {field, *view.header, std::vector<std::byte>(view.bytes, view.bytes + view.header->payload_bytes)});
      }
      participant->finish_window();
      ++windows;
      for (const auto& r : pending) {
        const pfc::client::FieldView view{&r.header, r.payload.data()};
        if (!comparison.compare(run, r.field, view) && require_identical)
          throw UserError(fmt::format("pfc-replay (--require-identical): {}; trace {}",
                                      comparison.by_field().at(r.field).first_difference, trace_file));
      }
      to_send = run.sent_in(w.index + 1);
    }
    std::printf("pfc-replay '%s': %llu windows played, %llu data messages sent; received:\n%s",
                participant->name().c_str(), static_cast<unsigned long long>(windows),
                static_cast<unsigned long long>(sent), comparison.summary().c_str());
    return pfc::exit_code::kSuccess;
  } catch (const pfc::client::RunStopped& e) {
    std::fprintf(stderr, "pfc-replay: %s\n", e.what());  // the coupler says why in its output
    return pfc::exit_code::kRunStopped;
  } catch (const UserError& e) {
    std::fprintf(stderr, "pfc-replay: %s\n", e.what());
    std::fflush(stderr);
    // Before connecting (a trace that does not fit the case): connect just to
    // report it, so that `pfc run` shows this message, not only an exit code.
    try {
      if (!participant && options && !me.role.empty())
        participant = std::make_unique<pfc::client::Participant>(me.role, me.offers, me.needs, *options);
      if (participant) participant->fail(e.what());
    } catch (const std::exception& again) {
      std::fprintf(stderr, "pfc-replay: could not report this to the coupler: %s\n", again.what());
    }
    return pfc::exit_code::kUserError;
  } catch (const std::exception& e) {
    // A bug, or a malformed message (pfc::client::MalformedMessage, already reported).
    std::fprintf(stderr, "pfc-replay: internal error: %s\n", e.what());
    try {
      if (participant) participant->fail(fmt::format("internal error: {}", e.what()));
    } catch (const std::exception& again) {
      std::fprintf(stderr, "pfc-replay: could not report this to the coupler: %s\n", again.what());
    }
    return pfc::exit_code::kInternalError;
  }
}
