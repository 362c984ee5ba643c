// pfc-rigidbody: the large body's motion as a pfc participant (role body), or
// alone (--standalone). Reads its input file (docs/rigidbody-service.md), then
// per window: reads the fluid traction and DEM contact forces of the previous
// window (window 0: contact forces zero, the fluid's traction that balances
// gravity), advances the body over the window, sends its
// kinematics at the window's end and writes one trajectory row.
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>

#include "pfc/client/participant.hpp"
#include "pfc/core/case_config.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"
#include "pfc/rigidbody/body_config.hpp"
#include "pfc/rigidbody/body_simulation.hpp"
#include "pfc/rigidbody/instability_guard.hpp"
#include "pfc/rigidbody/kinematics_row.hpp"
#include "pfc/rigidbody/received_forces.hpp"
#include "pfc/rigidbody/trajectory_writer.hpp"
#include "pfc/rigidbody/window_fluid_wrench.hpp"

namespace {

using pfc::protocol::fields::BodyKinematics;
using pfc::protocol::fields::BodyTraction;
using pfc::protocol::fields::ContactForces;
using pfc::rigidbody::Wrench;

// The received force and torque of `field`, none when it is not there
// (window 0, or a field the case does not give).
std::optional<Wrench> received(const pfc::client::Participant& p, const std::vector<std::string>& needs,
                               const char* field) {
  if (std::find(needs.begin(), needs.end(), field) == needs.end() || !p.has(field)) return std::nullopt;
  const auto view = p.read(field);
  return pfc::rigidbody::wrench_from_field(view.f64(), view.count(), field, view.header->sync_point);
}

void send(pfc::client::Participant& p, const pfc::rigidbody::RigidState& s) {
  const auto row = pfc::rigidbody::kinematics_row(s);
  p.write(BodyKinematics::name, row.data(), row.size());
}

// What this participant exchanges: the case file's entry for it, checked
// against what a body can do.
void fields_from_case(const pfc::client::ConnectOptions& options, std::vector<std::string>& offers,
                      std::vector<std::string>& needs) {
  offers = {BodyKinematics::name};
  needs = {BodyTraction::name};
  if (options.case_file.empty()) return;
  const std::string bin = std::filesystem::read_symlink("/proc/self/exe").parent_path().string();
  const pfc::CaseConfig config = pfc::load_case(options.case_file, {{"pfc_bin", bin}});
  const auto* me = config.find_participant(options.participant);
  if (!me) return;
  for (const auto& f : me->offers)
    if (f != BodyKinematics::name)
      throw pfc::UserError(fmt::format("{}: participant '{}' offers {}; pfc-rigidbody offers only {}",
                                       options.case_file, me->name, f, BodyKinematics::name));
  for (const auto& f : me->needs)
    if (f != BodyTraction::name && f != ContactForces::name)
      throw pfc::UserError(fmt::format("{}: participant '{}' needs {}; pfc-rigidbody reads only {} and {}",
                                       options.case_file, me->name, f, BodyTraction::name, ContactForces::name));
  offers = me->offers;
  needs = me->needs;
}

int run_standalone(const pfc::rigidbody::BodyConfig& config, double end, double dt) {
  if (!(dt > 0) || !(end > 0))
    throw pfc::UserError(fmt::format("--standalone needs --end and --dt, both positive (got {:g} and {:g})", end, dt));
  pfc::rigidbody::BodySimulation body(config);
  pfc::rigidbody::TrajectoryWriter out(config.trajectory);
  out.write(body.row());
  const auto steps = static_cast<std::int64_t>(std::llround(end / dt));
  if (std::abs(steps * dt - end) > 1e-9 * end)
    throw pfc::UserError(fmt::format("--end {:g} is not a whole number of --dt {:g}", end, dt));
  for (std::int64_t k = 0; k < steps; ++k) {
    body.advance(dt, 1, {}, {});
    out.write(body.row());
  }
  std::printf("pfc-rigidbody: %lld steps to t = %g s, %llu contact steps; trajectory %s\n",
              static_cast<long long>(steps), body.time(), static_cast<unsigned long long>(body.contact_steps()),
              config.trajectory.c_str());
  return pfc::exit_code::kSuccess;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pfc-rigidbody: 6-DOF rigid body (Newton-Euler, wall contact) as a pfc participant"};
  std::string input;
  bool standalone = false;
  double end = 0, dt = 0;
  app.add_option("--input", input, "the body's input file (YAML, docs/rigidbody-service.md)")->required();
  app.add_flag("--standalone", standalone, "run the body alone, without coupler (needs --end and --dt)");
  app.add_option("--end", end, "standalone: end time [s]");
  app.add_option("--dt", dt, "standalone: step and output interval [s]");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pfc::exit_code::of_command_line(app, e);
  }

  std::unique_ptr<pfc::client::Participant> participant;
  const auto report = [&](const std::string& message) {
    try {
      if (participant) participant->fail(message);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "pfc-rigidbody: could not report this to the coupler: %s\n", e.what());
    }
  };
  try {
    // Every input error shows before the first window (and before connecting).
    const pfc::rigidbody::BodyConfig config = pfc::rigidbody::load_body_config(input);
    if (standalone) return run_standalone(config, end, dt);

    const auto options = pfc::client::ConnectOptions::from_environment();
    std::vector<std::string> offers, needs;
    fields_from_case(options, offers, needs);
    participant = std::make_unique<pfc::client::Participant>("body", offers, needs, options);
    const bool sends = !offers.empty();

    pfc::rigidbody::BodySimulation body(config);
    pfc::rigidbody::TrajectoryWriter out(config.trajectory);
    pfc::rigidbody::InstabilityGuard guard(config.guard);
    out.write(body.row());
    pfc::client::Window w;
    std::uint64_t windows = 0;
    const bool fluid_coupled = std::find(needs.begin(), needs.end(), BodyTraction::name) != needs.end();
    while (participant->next_window(w)) {
      // The start-up window: the fluid's first traction comes at its end, and
      // the fluid holds the body until then (window_fluid_wrench.hpp).
      const Wrench fluid = fluid_coupled ? pfc::rigidbody::window_fluid_wrench(
                                               body, received(*participant, needs, BodyTraction::name), guard, w.index)
                                         : Wrench{};
      const Wrench dem = received(*participant, needs, ContactForces::name).value_or(Wrench{});
      body.advance(w.length, w.substeps, fluid, dem);
      participant->heartbeat();
      if (sends) send(*participant, body.shape_state());
      participant->finish_window();
      out.write(body.row());
      ++windows;
    }
    pfc::protocol::EndReport end_report;
    end_report.counters = {{"windows", static_cast<double>(windows)},
                           {"contact steps", static_cast<double>(body.contact_steps())}};
    participant->set_end_report(end_report);
    const std::string held = body.hold_note();
    std::printf("pfc-rigidbody '%s': %llu windows, %llu contact steps%s; trajectory %s\n", participant->name().c_str(),
                static_cast<unsigned long long>(windows), static_cast<unsigned long long>(body.contact_steps()),
                held.c_str(), config.trajectory.c_str());
    return pfc::exit_code::kSuccess;
  } catch (const pfc::client::RunStopped& e) {
    std::fprintf(stderr, "pfc-rigidbody: %s\n", e.what());
    return pfc::exit_code::kRunStopped;
  } catch (const pfc::UserError& e) {
    std::fprintf(stderr, "pfc-rigidbody: %s\n", e.what());
    report(e.what());
    return pfc::exit_code::kUserError;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pfc-rigidbody: internal error: %s\n", e.what());
    report(fmt::format("internal error: {}", e.what()));
    return pfc::exit_code::kInternalError;
  }
}
