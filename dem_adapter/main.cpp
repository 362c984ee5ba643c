// pfc-liggghts: the DEM participant. It links libliggghts (unmodified) and drives
// the user's own LIGGGHTS input script. Per coupling window it
//   1. applies the hydrodynamic forces received from the fluid to the particles,
//      by tag (fix couple/cfd/force, or couple/cfd/force/implicit),
//   2. runs the window's DEM steps (`run N pre no post no`, in chunks with heartbeats),
//   3. gathers x, v, radius and density by tag and sends particle_state [N, 9],
//      after checking that no particle was lost (particle_ledger.hpp) or blew up
//      (blowup_guard.hpp).
// With --body-mesh NAME, the body is the wall mesh NAME of the script: moved to
// the received body_kinematics each window, and the particles' force on it sent
// as contact_forces (body_coupling.hpp); with --body-dynamics FILE as well, this
// program integrates the body itself, sub-cycled with the DEM, and sends
// body_kinematics (hosted_body.hpp).
// What the script must contain and what is exchanged: docs/dem-adapter.md.
#include <fmt/format.h>
#include <mpi.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>

#include "blowup_guard.hpp"
#include "body_coupling.hpp"
#include "body_wall_mesh.hpp"
#include "hosted_body.hpp"
#include "liggghts_session.hpp"
#include "particle_ledger.hpp"
#include "pfc/client/participant.hpp"
#include "pfc/core/case_config.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"
#include "pfc/rigidbody/body_config.hpp"
#include "script_check.hpp"
#include "window_timings.hpp"

namespace fs = std::filesystem;
using pfc::UserError;
using pfc::client::Participant;
using pfc::dem::Coupling;
using pfc::dem::Liggghts;
using pfc::dem::TagArray;
using pfc::dem::WindowTimings;
using pfc::protocol::fields::BodyKinematics;
using pfc::protocol::fields::BodyTraction;
using pfc::protocol::fields::ContactForces;
using pfc::protocol::fields::ParticleDragImplicit;
using pfc::protocol::fields::ParticleForces;
using pfc::protocol::fields::ParticleRemovals;
using pfc::protocol::fields::ParticleState;
using Clock = std::chrono::steady_clock;

namespace {

constexpr const char* kRole = "dem";

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// What an exit() in the middle of LIGGGHTS (its Error::all) needs to report the
// failure to the coupler: LIGGGHTS does not return after an error.
struct ExitReport {
  std::unique_ptr<Participant> participant;
  std::optional<pfc::client::ConnectOptions> connect;  // set when started by `pfc run`
  std::vector<std::string> offers, needs;
  std::string log_file, screen_file;
  std::string activity;        // what LIGGGHTS is doing, for the message
  std::string body_mesh_lost;  // with --body-mesh: what to do when LIGGGHTS loses mesh elements
};
// LIGGGHTS is at work: an exit now is its error stop. Plain globals, readable
// from the MPI hooks at any time, even while statics are destroyed.
bool g_liggghts_running = false;
bool g_liggghts_error_stop = false;  // it stopped with an error: reported, the exit code is ours
ExitReport& exit_report() {
  static ExitReport r;
  return r;
}

bool mpi_finalized() {
  int done = 0;
  MPI_Finalized(&done);
  return done != 0;
}

// MPI for LIGGGHTS (and the mpi transport): initialised here unless already,
// finalised at the end.
struct MpiSession {
  void init() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised) return;
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    owns = true;
  }
  ~MpiSession() {
    if (owns && !mpi_finalized()) PMPI_Finalize();  // not through the hook below
  }
  bool owns = false;
};
MpiSession& mpi_session() {
  static MpiSession s;
  return s;
}

// Prints the message and stops the run through the coupler: with the open
// connection, or, before connecting, by connecting just to report it (so that
// `pfc run` shows the message itself, not only an exit code; with the mpi
// transport the coupler would otherwise wait forever for this process).
void report_failure(const std::string& message) {
  std::fprintf(stderr, "pfc-liggghts: %s\n", message.c_str());
  std::fflush(stderr);
  ExitReport& r = exit_report();
  const bool mpi_transport = r.connect && r.connect->transport == "mpi";
  if (mpi_transport && mpi_finalized()) {
    r.participant.release();  // MPI is gone: nothing can be sent or closed cleanly any more
    return;
  }
  try {
    if (!r.participant && r.connect) {
      if (mpi_transport) mpi_session().init();
      r.participant = std::make_unique<Participant>(kRole, r.offers, r.needs, *r.connect);
    }
    if (r.participant) r.participant->fail(message);  // sends nothing if the coupler stopped the run
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pfc-liggghts: could not report this to the coupler: %s\n", e.what());
  }
  r.participant.reset();  // closing the connection lets the last message leave before the process ends
}

// LIGGGHTS ends the process while at work: that is its error stop. Reports what
// it wrote about the error.
void report_liggghts_stop() {
  if (!g_liggghts_running) return;
  g_liggghts_running = false;
  g_liggghts_error_stop = true;
  ExitReport& r = exit_report();
  const std::string error = pfc::dem::error_report(r.screen_file, r.log_file);
  std::error_code ec;
  std::string files = fs::absolute(r.log_file, ec).string();
  if (r.screen_file != "-" && r.screen_file != "/dev/null") files += " and " + fs::absolute(r.screen_file, ec).string();
  // LIGGGHTS' own words for a mesh reaching the box's faces do not name the remedy.
  const bool mesh_lost = !r.body_mesh_lost.empty() && error.find("elements have been lost") != std::string::npos;
  report_failure(fmt::format("LIGGGHTS stopped with an error {}: {}; {}see its output in {}", r.activity,
                             error.empty() ? std::string("(it wrote no ERROR line)") : error,
                             mesh_lost ? r.body_mesh_lost + "; " : std::string(), files));
}

// LIGGGHTS' Error::all ends the process with exit(1) (after MPI_Finalize). Its
// errors are the script's or the simulation's, so pfc-liggghts exits with the
// user-error code instead, as for its own checks (exit_codes.hpp); _Exit,
// because exit() is already under way.
void on_exit() {
  report_liggghts_stop();
  if (g_liggghts_error_stop) {
    std::fflush(nullptr);
    std::_Exit(pfc::exit_code::kUserError);
  }
}

// This participant's entry in the case file: its substeps per window (for the
// lines the script check suggests; 0 when unknown) and what it offers and needs.
struct CaseEntry {
  bool found = false;
  int substeps = 0;
  std::vector<std::string> offers, needs;
  bool offers_field(const char* f) const { return std::find(offers.begin(), offers.end(), f) != offers.end(); }
  bool needs_field(const char* f) const { return std::find(needs.begin(), needs.end(), f) != needs.end(); }
};
CaseEntry case_entry(const std::optional<pfc::client::ConnectOptions>& connect) {
  CaseEntry entry;
  if (!connect || connect->case_file.empty()) return entry;
  try {
    const std::string bin = fs::read_symlink("/proc/self/exe").parent_path().string();
    const pfc::CaseConfig config = pfc::load_case(connect->case_file, {{"pfc_bin", bin}});
    if (const auto* me = config.find_participant(connect->participant))
      entry = {true, me->substeps, me->offers, me->needs};
  } catch (const std::exception&) {
  }
  return entry;
}

// The body's fields follow the case file: the mesh moves if the participant
// needs body_kinematics, and contact_forces go out if it offers them; hosting
// the body (--body-dynamics), it offers body_kinematics and may need
// body_traction. Without the fluid's particle_forces in its needs, a DEM with
// a body has no fluid.
void body_fields(const CaseEntry& entry, const std::string& body_mesh, const std::string& body_dynamics,
                 const std::string& case_file, const std::string& participant, std::vector<std::string>& offers,
                 std::vector<std::string>& needs) {
  const bool kinematics = entry.needs_field(BodyKinematics::name);
  const bool forces = entry.offers_field(ContactForces::name);
  const bool hosts = entry.offers_field(BodyKinematics::name);
  const bool traction = entry.needs_field(BodyTraction::name);
  const auto refuse = [&](const std::string& why) {
    // Connects as the case file says, to report this.
    offers = entry.offers;
    needs = entry.needs;
    throw UserError(fmt::format("{}: participant '{}' {}", case_file, participant, why));
  };
  if (entry.found && !body_dynamics.empty() && !hosts)
    refuse(
        fmt::format("has --body-dynamics {} (pfc-liggghts integrates the body) but does not offer {}: add {} to "
                    "its offers, and take it from the fluid's and body's participants",
                    body_dynamics, BodyKinematics::name, BodyKinematics::name));
  if ((hosts || traction) && body_dynamics.empty())
    refuse(
        fmt::format("{} {}, which pfc-liggghts does only when it integrates the body: add `--body-dynamics "
                    "BODY.yaml` (the body's input file, as for pfc-rigidbody) and `--body-mesh NAME` to its args, "
                    "or leave the body to a pfc-rigidbody participant",
                    hosts ? "offers" : "needs", hosts ? BodyKinematics::name : BodyTraction::name));
  if (hosts && kinematics)
    refuse(
        fmt::format("both offers and needs {}: integrating the body (--body-dynamics), it moves its mesh itself; "
                    "remove {} from its needs",
                    BodyKinematics::name, BodyKinematics::name));
  if (body_mesh.empty() && !body_dynamics.empty())
    refuse(
        fmt::format("has --body-dynamics {} but no --body-mesh NAME: name the body's `fix NAME all "
                    "mesh/surface/stress ...` of the LIGGGHTS script",
                    body_dynamics));
  if (body_mesh.empty()) {
    if (!kinematics && !forces) return;
    // Connects as the case file says, to report this.
    offers = entry.offers;
    needs = entry.needs;
    throw UserError(fmt::format(
        "{}: participant '{}' {} {}, but pfc-liggghts has no body mesh: add `--body-mesh NAME` to its args, NAME "
        "the `fix NAME all mesh/surface/stress ...` of the body in the LIGGGHTS script",
        case_file, participant, kinematics ? "needs" : "offers",
        kinematics ? BodyKinematics::name : ContactForces::name));
  }
  if (!entry.found) return;
  if (!entry.needs_field(ParticleForces::name)) needs.clear();
  if (kinematics) needs.push_back(BodyKinematics::name);
  if (traction) needs.push_back(BodyTraction::name);
  if (forces) offers.push_back(ContactForces::name);
  if (hosts) offers.push_back(BodyKinematics::name);
}

const char* kind_of(double v) { return std::isnan(v) ? "NaN" : "Inf"; }

class DemAdapter {
 public:
  DemAdapter(Participant& participant, Liggghts& lmp, const std::string& script, Coupling coupling, bool remove_outside,
             const pfc::client::ConnectOptions& connect, double chunk_seconds, const std::string& timings_file,
             pfc::dem::LostParticles lost_particles, double max_speed, pfc::dem::BodyWallMesh* body_mesh,
             pfc::dem::BodyCoupling* body, pfc::dem::HostedBody* hosted)
      : p_(participant),
        lmp_(lmp),
        script_(script),
        case_file_(connect.case_file),
        coupling_(coupling),
        timings_file_(timings_file),
        remove_outside_(remove_outside),
        fluid_(std::find(exit_report().needs.begin(), exit_report().needs.end(), ParticleForces::name) !=
               exit_report().needs.end()),
        body_mesh_(body_mesh),
        body_(body),
        hosted_(hosted),
        ledger_({p_.name(), script, lmp.box(), p_.welcome().window}, lost_particles),
        guard_({p_.name(), implicit() ? "implicit" : "explicit", lmp.box(), p_.welcome().window, lmp.timestep()},
               max_speed) {
    // A chunk of DEM steps takes about this long between two heartbeats: well
    // inside the coupler's silence timeout (heartbeat() sends at most every timeout/4).
    chunk_seconds_ = chunk_seconds > 0
                         ? chunk_seconds
                         : std::clamp(std::chrono::duration<double>(connect.timeout).count() / 8, 0.05, 5.0);
  }

  // The DEM must advance exactly one coupling window per window.
  void check_timestep() const {
    const auto& w = p_.welcome();
    const double dt = lmp_.timestep();
    const double covered = dt * w.substeps;
    if (std::abs(covered - w.window) <= 1e-9 * w.window) return;
    const double steps = w.window / dt;
    const bool whole = std::abs(steps - std::round(steps)) <= 1e-9 * steps && std::round(steps) >= 1;
    const std::string case_file = case_file_.empty() ? std::string("the case file") : case_file_;
    throw UserError(fmt::format(
        "participant '{}': the LIGGGHTS script {} sets the DEM timestep {:.9g} s, and {} steps of it (the "
        "participant's substeps per window, window / dt in the case file) make {:.9g} s, not the coupling window "
        "{:.9g} s: set `timestep {:.9g}` in {}{}",
        p_.name(), script_, dt, w.substeps, covered, w.window, w.window / w.substeps, script_,
        whole ? fmt::format(", or dt: {:.9g} for participant '{}' in {} ({} DEM steps per window)", dt, p_.name(),
                            case_file, static_cast<long long>(std::round(steps)))
              : std::string()));
  }

  void run() {
    const auto& w0 = p_.welcome();
    std::printf(
        "pfc-liggghts '%s': script %s, %s coupling, DEM timestep %.9g s, %d DEM steps per window of %.9g s, "
        "%lld particles (max tag %d) at t = %.9g s\n",
        p_.name().c_str(), script_.c_str(), implicit() ? "implicit" : "explicit", lmp_.timestep(), w0.substeps,
        w0.window, lmp_.natoms(), lmp_.max_tag(), lmp_.time());
    std::fflush(stdout);
    pfc::client::Window w;
    const auto started = Clock::now();
    for (;;) {
      // Every piece of the window is timed (steady_clock, ~20 ns a reading) for
      // the timings file: LIGGGHTS, our own work, the client calls.
      WindowTimings t;
      const auto wait_started = Clock::now();
      if (!p_.next_window(w)) break;
      t.started = Clock::now();
      t.seconds_client_wait = std::chrono::duration<double>(t.started - wait_started).count();
      t.window = w.index;
      t.time = w.time;
      exit_report().activity = fmt::format("in window {} (t = {:.9g} s)", w.index, w.time);
      auto t0 = Clock::now();
      if (windows_ == 0) start_ledger(w);
      apply_received(w);
      if (body_) body_->start_window(p_, w);
      if (hosted_) hosted_->start_window(p_, w);
      t.seconds_adapter += seconds_since(t0);
      if (hosted_)
        run_chunks_with_body(w.substeps, t);
      else
        run_substeps(w.substeps, t);
      t0 = Clock::now();
      if (body_) send_contact_forces(w);
      if (hosted_) hosted_->finish_window(p_);
      gather_state(w);
      guard_.check(sent_rows(), w.index, w.time);
      ledger_.update(sent_rows(), w.index, w.time);
      report_at_end();
      t.seconds_adapter += seconds_since(t0);
      t0 = Clock::now();
      p_.write(ParticleState::name, pfc::protocol::ElementType::f64, {sent_tags_.size(), ParticleState::width},
               state_.data());
      p_.finish_window();
      t.finished = Clock::now();
      t.seconds_client_send += std::chrono::duration<double>(t.finished - t0).count();
      t.particles = sent_tags_.size();
      timings_file_.write(t);
      adapter_seconds_ += t.seconds_adapter;
      ++windows_;
    }
    std::printf(
        "pfc-liggghts '%s': %llu windows, %lld DEM steps, %zu particles at the end (max tag %d); "
        "%.3f s in all: %.3f s in LIGGGHTS runs (%llu of them), %.3f s applying and gathering particle data\n",
        p_.name().c_str(), static_cast<unsigned long long>(windows_), steps_, sent_tags_.size(), lmp_.max_tag(),
        seconds_since(started), run_seconds_, static_cast<unsigned long long>(runs_), adapter_seconds_);
    if (body_ && body_mesh_)
      std::printf("pfc-liggghts '%s': body mesh %s: largest offset from the body's pose at a window's end %.3g m\n",
                  p_.name().c_str(), body_mesh_->context().fix.c_str(), body_->largest_offset());
    if (hosted_)
      std::printf("pfc-liggghts '%s': the body advanced in %llu chunks of %d DEM steps, %llu wall contact steps%s\n",
                  p_.name().c_str(), static_cast<unsigned long long>(hosted_->chunks()), hosted_->chunk_steps(),
                  static_cast<unsigned long long>(hosted_->contact_steps()), hosted_->hold_note().c_str());
  }

 private:
  bool implicit() const { return coupling_ == Coupling::implicit_drag; }
  pfc::dem::StateRows sent_rows() const { return {state_.data(), sent_tags_.size(), ParticleState::width}; }
  // The particles before the first window's steps: what the first particle_state
  // is compared with (none of them is sent).
  void start_ledger(const pfc::client::Window& first) {
    pfc::client::Window at_start = first;
    at_start.length = 0;
    gather_state(at_start);
    if (body_mesh_ && !body_mesh_->check_no_particle_inside(sent_rows()))
      std::printf(
          "pfc-liggghts '%s': the body mesh %s is not closed: whether particles start inside it is not "
          "checked\n",
          p_.name().c_str(), body_mesh_->context().fix.c_str());
    ledger_.start(sent_rows());
    sent_tags_.clear();
    state_.clear();
    report_at_end();
  }
  // The run's particle balance and speeds, for pfc run's summary (the bye's end report).
  void report_at_end() {
    pfc::protocol::EndReport report;
    ledger_.add_to(report);
    guard_.add_to(report);
    p_.set_end_report(std::move(report));
  }

  // Checks shape and values of a per-particle array the fluid sent for the rows
  // of the last particle_state; returns its values.
  template <class Field>
  const double* checked_rows(const pfc::client::FieldView& view, const pfc::client::Window& w) const {
    const char* field = Field::name;
    constexpr std::size_t width = Field::width;
    const auto& h = *view.header;
    const std::uint64_t n = sent_tags_.size();
    if (h.element_type != pfc::protocol::ElementType::f64 || h.rank != 2 || h.shape[0] != n ||
        h.shape[1] != static_cast<std::uint64_t>(width)) {
      std::string shape;
      for (int i = 0; i < h.rank; ++i) shape += (i ? ", " : "") + std::to_string(h.shape[i]);
      throw UserError(fmt::format(
          "participant '{}': field {} received at sync point {} (produced in window {}) is {} [{}], expected f64 "
          "[{}, {}]: one row per particle of the last particle_state sent ({} particles), in its row order "
          "(protocols/fields.md)",
          p_.name(), field, w.index, h.sync_point, pfc::protocol::to_string(h.element_type), shape, n, width, n));
    }
    const double* v = view.f64();
    for (std::uint64_t i = 0; i < n; ++i)
      for (std::size_t c = 0; c < width; ++c)
        if (!std::isfinite(v[i * width + c]))
          throw UserError(fmt::format(
              "participant '{}': field {} received at sync point {} (t = {:.9g} s, produced in window {}) holds {} "
              "in {} of particle tag {} (row {} of {}); the fluid's value is invalid: check the fluid participant "
              "and its log",
              p_.name(), field, w.index, w.time, h.sync_point, kind_of(v[i * width + c]), Field::columns[c],
              sent_tags_[i], i, n));
    return v;
  }

  // Sets a LIGGGHTS per-particle property from the rows received, by the tag
  // each row had in the last particle_state. Rows of particles deleted since are
  // dropped; particles inserted since get 0 until the fluid has seen them.
  void scatter_by_tag(const double* values, std::size_t stride, std::size_t first_column, const char* name,
                      const char* type, TagArray& a) {
    const int max_tag = lmp_.max_tag();
    a.resize(max_tag);
    for (std::size_t i = 0; i < sent_tags_.size(); ++i) {
      const int tag = sent_tags_[i];
      if (tag > max_tag) continue;
      for (int c = 0; c < a.width(); ++c) a.row(tag)[c] = values[i * stride + first_column + c];
    }
    lmp_.scatter(name, type, a);
  }

  void apply_received(const pfc::client::Window& w) {
    // The data of one window is applied once: an older message still in the
    // inbox belongs to an older particle_state.
    if (fluid_ && p_.has(ParticleForces::name)) {
      const auto view = p_.read(ParticleForces::name);
      if (view.header->sync_point != applied_forces_) {
        const double* f = checked_rows<ParticleForces>(view, w);
        scatter_by_tag(f, ParticleForces::width, ParticleForces::fx, "dragforce", "vector-atom", force_);
        applied_forces_ = view.header->sync_point;
      }
    }
    if (fluid_ && implicit() && p_.has(ParticleDragImplicit::name)) {
      const auto view = p_.read(ParticleDragImplicit::name);
      if (view.header->sync_point != applied_implicit_) {
        const double* d = checked_rows<ParticleDragImplicit>(view, w);
        scatter_by_tag(d, ParticleDragImplicit::width, ParticleDragImplicit::ksl, "Ksl", "scalar-atom", ksl_);
        scatter_by_tag(d, ParticleDragImplicit::width, ParticleDragImplicit::ufx, "uf", "vector-atom", uf_);
        applied_implicit_ = view.header->sync_point;
      }
    }
    if (fluid_ && remove_outside_ && p_.has(ParticleRemovals::name)) {
      const auto view = p_.read(ParticleRemovals::name);
      if (view.header->sync_point != applied_removals_) {
        remove_particles(view, w);
        applied_removals_ = view.header->sync_point;
      }
    }
  }

  // The particles the fluid found outside its mesh (outsideParticles remove):
  // deleted before the window's steps, so the next particle_state has them no more.
  void remove_particles(const pfc::client::FieldView& view, const pfc::client::Window& w) {
    const auto& h = *view.header;
    if (h.element_type != pfc::protocol::ElementType::f64 || h.rank != 1)
      throw UserError(
          fmt::format("participant '{}': field {} received at sync point {} is not f64 [M] (particle "
                      "tags, protocols/fields.md)",
                      p_.name(), ParticleRemovals::name, w.index));
    std::vector<int> tags;
    const int max_tag = lmp_.max_tag();
    for (std::uint64_t i = 0; i < h.shape[0]; ++i) {
      const double t = view.f64()[i];
      if (!(std::isfinite(t) && t >= 1 && t == std::floor(t)))
        throw UserError(
            fmt::format("participant '{}': field {} received at sync point {} holds {} in row {}, not a "
                        "particle tag",
                        p_.name(), ParticleRemovals::name, w.index, t, i));
      if (t <= max_tag) tags.push_back(static_cast<int>(t));
    }
    if (tags.empty()) return;
    lmp_.delete_particles(tags);
    ledger_.removed_on_request(tags);
    removed_ += tags.size();
    std::printf(
        "pfc-liggghts '%s': window %llu (t = %.9g s): removed %zu particle(s) outside the fluid mesh "
        "(%llu so far), %lld left\n",
        p_.name().c_str(), static_cast<unsigned long long>(w.index), w.time, tags.size(),
        static_cast<unsigned long long>(removed_), lmp_.natoms());
    std::fflush(stdout);
  }

  // The particles' mean force and torque on the body over the window's steps.
  void send_contact_forces(const pfc::client::Window& w) {
    const auto mean = body_->finish_window(w);
    if (!body_->sends_forces()) return;
    for (std::size_t c = 0; c < ContactForces::width; ++c)
      if (!std::isfinite(mean[c]))
        throw UserError(fmt::format(
            "participant '{}': contact_forces to send at sync point {} (t = {:.9g} s) holds {} in {}: LIGGGHTS "
            "diverged: check the DEM timestep {:.6g} s against the contact stiffness",
            p_.name(), w.index, w.time, kind_of(mean[c]), ContactForces::columns[c], lmp_.timestep()));
    p_.write(ContactForces::name, mean.data(), ContactForces::width);
  }

  // The window's DEM steps with the body hosted: chunks of its steps, the body
  // and its mesh advanced before each, the particles' force on it read after
  // (hosted_body.hpp); a heartbeat after each chunk.
  void run_chunks_with_body(int substeps, WindowTimings& t) {
    const int n = hosted_->chunk_steps();
    const auto t0 = Clock::now();
    double in_liggghts = 0;
    for (int done = 0; done < substeps; done += n) {
      hosted_->before_chunk(n);
      const auto run_started = Clock::now();
      if (body_->per_step()) {
        for (int s = 0; s < n; ++s) {
          lmp_.run(1);
          body_->after_step();
        }
        runs_ += static_cast<std::uint64_t>(n);
      } else {
        lmp_.run(n);
        ++runs_;
      }
      in_liggghts += seconds_since(run_started);
      hosted_->after_chunk(body_->finish_chunk(n));
      p_.heartbeat();
    }
    run_seconds_ += in_liggghts;
    t.seconds_liggghts += in_liggghts;
    t.seconds_adapter += seconds_since(t0) - in_liggghts;
    t.dem_steps += substeps;
    steps_ += substeps;
  }

  // The window's DEM steps, in chunks short enough for a heartbeat in between;
  // one step at a time when the body's force is summed at every step.
  void run_substeps(int substeps, WindowTimings& t) {
    if (body_ && body_->per_step()) {
      const auto t0 = Clock::now();
      for (int s = 0; s < substeps; ++s) {
        lmp_.run(1);
        body_->after_step();
        p_.heartbeat();
      }
      const double seconds = seconds_since(t0);
      run_seconds_ += seconds;
      t.seconds_liggghts += seconds;
      t.dem_steps += substeps;
      runs_ += static_cast<std::uint64_t>(substeps);
      steps_ += substeps;
      return;
    }
    long long left = substeps;
    if (chunk_ <= 0) chunk_ = std::min<long long>(substeps, 10);  // the first chunk measures the speed
    while (left > 0) {
      const long long n = std::min(chunk_, left);
      const auto t0 = Clock::now();
      lmp_.run(n);
      const double seconds = seconds_since(t0);
      run_seconds_ += seconds;
      t.seconds_liggghts += seconds;
      t.dem_steps += n;
      ++runs_;
      steps_ += n;
      left -= n;
      const auto beat = Clock::now();
      p_.heartbeat();
      t.seconds_client_send += seconds_since(beat);
      const double per_step = std::max(seconds / static_cast<double>(n), 1e-9);
      chunk_ = std::clamp<long long>(static_cast<long long>(chunk_seconds_ / per_step), 1, substeps);
    }
  }

  // Fills state_ and sent_tags_ with the particle_state to send: every particle
  // by increasing tag, checked for NaN/Inf.
  void gather_state(const pfc::client::Window& w) {
    lmp_.gather("x", "vector-atom", x_);
    lmp_.gather("v", "vector-atom", v_);
    lmp_.gather("radius", "scalar-atom", radius_);
    lmp_.gather_density(density_);
    const int max_tag = radius_.max_tag();
    const std::size_t before = sent_tags_.size();
    sent_tags_.clear();
    state_.clear();
    // A tag without a particle has radius 0 (LIGGGHTS zeroes what it does not fill).
    for (int tag = 1; tag <= max_tag; ++tag) {
      const double r = radius_.row(tag)[0];
      if (r == 0.0) continue;
      const double* x = x_.row(tag);
      const double* v = v_.row(tag);
      double row[ParticleState::width];
      row[ParticleState::tag] = static_cast<double>(tag);
      row[ParticleState::x] = x[0];
      row[ParticleState::y] = x[1];
      row[ParticleState::z] = x[2];
      row[ParticleState::vx] = v[0];
      row[ParticleState::vy] = v[1];
      row[ParticleState::vz] = v[2];
      row[ParticleState::radius] = r;
      row[ParticleState::density] = density_.row(tag)[0];
      for (std::size_t c = ParticleState::x; c < ParticleState::width; ++c)
        if (!std::isfinite(row[c]))
          throw UserError(fmt::format(
              "participant '{}': particle_state to send at sync point {} (t = {:.9g} s) holds {} in {} of particle "
              "tag {} (x, y, z = {:.6g}, {:.6g}, {:.6g}; v = {:.6g}, {:.6g}, {:.6g}); LIGGGHTS diverged: check the "
              "DEM timestep {:.6g} s against the contact stiffness, and the forces the fluid sent",
              p_.name(), w.index, w.time, kind_of(row[c]), ParticleState::columns[c], tag, x[0], x[1], x[2], v[0], v[1],
              v[2], lmp_.timestep()));
      state_.insert(state_.end(), row, row + ParticleState::width);
      sent_tags_.push_back(tag);
    }
    if (sent_tags_.size() != before || windows_ == 0) {
      std::printf("pfc-liggghts '%s': window %llu (t = %.9g s): %zu particles (max tag %d)\n", p_.name().c_str(),
                  static_cast<unsigned long long>(w.index), w.time + w.length, sent_tags_.size(), max_tag);
      std::fflush(stdout);
    }
  }

  Participant& p_;
  Liggghts& lmp_;
  std::string script_;
  std::string case_file_;
  Coupling coupling_;
  pfc::dem::WindowTimingsFile timings_file_;
  bool remove_outside_ = false;                  // --remove-outside: needs particle_removals
  bool fluid_ = true;                            // needs particle_forces (a DEM with a body may have no fluid)
  pfc::dem::BodyWallMesh* body_mesh_ = nullptr;  // --body-mesh
  pfc::dem::BodyCoupling* body_ = nullptr;
  pfc::dem::HostedBody* hosted_ = nullptr;  // --body-dynamics
  std::uint64_t removed_ = 0;
  double chunk_seconds_ = 1;
  long long chunk_ = 0;
  std::vector<int> sent_tags_;  // tag of each row of the last particle_state sent
  std::vector<double> state_;
  TagArray x_{3}, v_{3}, radius_{1}, density_{1}, force_{3}, ksl_{1}, uf_{3};
  pfc::dem::ParticleLedger ledger_;
  pfc::dem::BlowupGuard guard_;
  std::uint64_t applied_forces_ = pfc::protocol::kNoSyncPoint, applied_implicit_ = pfc::protocol::kNoSyncPoint,
                applied_removals_ = pfc::protocol::kNoSyncPoint;
  std::uint64_t windows_ = 0, runs_ = 0;
  long long steps_ = 0;
  double run_seconds_ = 0, adapter_seconds_ = 0;
};

}  // namespace

// MPI_Finalize and MPI_Abort of this program, replacing MPI's through its
// profiling interface (docs/dem-adapter.md, "MPI_Finalize and MPI_Abort in
// pfc-liggghts"). LIGGGHTS stops on an error with MPI_Finalize + exit(1)
// (Error::all) or with MPI_Abort (Error::one, which runs no exit handlers):
// while LIGGGHTS is at work, these report the error to the coupler first,
// while MPI still works. Outside its work they are MPI's own. Defined here, in
// the program, so that they apply to pfc-liggghts alone.
extern "C" int MPI_Finalize() {
  report_liggghts_stop();
  return PMPI_Finalize();
}

extern "C" int MPI_Abort(MPI_Comm comm, int errorcode) {
  report_liggghts_stop();
  return PMPI_Abort(comm, g_liggghts_error_stop ? pfc::exit_code::kUserError : errorcode);
}

int main(int argc, char** argv) {
  CLI::App app{
      "pfc-liggghts: the DEM participant of a pfc run; drives your LIGGGHTS input script and exchanges particle "
      "data by tag (docs/dem-adapter.md)"};
  std::string script, coupling_name = "explicit", log_file = "log.liggghts", screen = "screen.liggghts";
  std::string timings_file = "pfc-liggghts-timings.csv";
  bool check_only = false;
  bool remove_outside = false;
  double chunk_seconds = 0, max_speed = 0;
  std::string lost_particles = "stop";
  std::string body_mesh_name, body_pose_file = "pfc-liggghts-body.csv", body_dynamics;
  int body_chunk_steps = 2;
  app.add_option("--script", script, "LIGGGHTS input script (relative to the working directory)")->required();
  app.add_option("--coupling", coupling_name,
                 "explicit: the fluid sends particle_forces, applied by fix couple/cfd/force; implicit: it also sends "
                 "particle_drag_implicit (Ksl, uf), applied by fix couple/cfd/force/implicit")
      ->check(CLI::IsMember({"explicit", "implicit"}));
  app.add_option("--log", log_file, "LIGGGHTS log file (default log.liggghts in the working directory)");
  app.add_option("--screen", screen,
                 "file for LIGGGHTS' screen output (default screen.liggghts in the working directory); /dev/null; or "
                 "- for this program's output, which pfc run writes to the participant's log");
  app.add_option("--chunk-seconds", chunk_seconds,
                 "wall time of one LIGGGHTS run between two heartbeats (default: the case's transport.timeout / 8, "
                 "at most 5 s); a window's DEM steps run in as many chunks as needed");
  app.add_option("--timings", timings_file,
                 "CSV of where each window's wall time went: LIGGGHTS runs, this adapter, the pfc client calls "
                 "(default pfc-liggghts-timings.csv in the working directory; none: no file)");
  app.add_flag("--remove-outside", remove_outside,
               "delete the particles the fluid reports outside its mesh (field particle_removals, sent by "
               "pfcFluidFoam with outsideParticles remove in constant/couplingProperties); list the field in this "
               "participant's needs and the fluid's offers in the case file");
  app.add_option("--lost-particles", lost_particles,
                 "a particle that LIGGGHTS deletes without being asked to (it left the box, a fix deleted it): stop "
                 "(default) stops the run naming it; warn warns per window and counts them in the run's summary")
      ->check(CLI::IsMember({"stop", "warn"}));
  app.add_option("--max-speed", max_speed,
                 "particle speed [m/s] above which the run stops as an unstable coupling (default: the DEM box's "
                 "largest extent per coupling window)")
      ->check(CLI::PositiveNumber);
  app.add_option("--body-mesh", body_mesh_name,
                 "the body's wall mesh: NAME of a `fix NAME all mesh/surface/stress file X.stl ... reference_point X Y "
                 "Z` in the script; moved to the body's pose each window if the participant needs body_kinematics, "
                 "the particles' force on it sent if it offers contact_forces");
  app.add_option("--body-dynamics", body_dynamics,
                 "integrate the body here, sub-cycled with the DEM: its input file (YAML, as pfc-rigidbody's "
                 "--input; docs/rigidbody-service.md); the participant offers body_kinematics and needs "
                 "body_traction, and needs --body-mesh");
  app.add_option("--body-chunk-steps", body_chunk_steps,
                 "with --body-dynamics: DEM steps per body step; the particles' force on the body reaches it one "
                 "chunk later (default 2; a divisor of the window's DEM steps)")
      ->check(CLI::PositiveNumber);
  app.add_option("--body-pose-file", body_pose_file,
                 "CSV of the body mesh's pose and the force sent, one row per window (default "
                 "pfc-liggghts-body.csv in the working directory; none: no file)");
  app.add_flag("--check", check_only,
               "only check the script and run it up to the first coupling window, without connecting to a coupler");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return pfc::exit_code::of_command_line(app, e);
  }
  const Coupling coupling = coupling_name == "implicit" ? Coupling::implicit_drag : Coupling::explicit_forces;

  // Created before the exit handler is registered, so destroyed after it ran.
  MpiSession& mpi = mpi_session();
  ExitReport& report = exit_report();
  std::atexit(on_exit);
  report.offers = {ParticleState::name};
  report.needs = {ParticleForces::name};
  if (coupling == Coupling::implicit_drag) report.needs.push_back(ParticleDragImplicit::name);
  if (remove_outside) report.needs.push_back(ParticleRemovals::name);
  report.log_file = log_file;
  report.screen_file = screen;
  try {
    if (!check_only && std::getenv("PFC_PARTICIPANT")) report.connect = pfc::client::ConnectOptions::from_environment();
    // 1. The script's text, before any LAMMPS object exists.
    const CaseEntry entry = case_entry(report.connect);
    // The fields first: a report of what follows connects with them.
    if (report.connect)
      body_fields(entry, body_mesh_name, body_dynamics, report.connect->case_file, report.connect->participant,
                  report.offers, report.needs);
    // The body's input, before LIGGGHTS runs: its errors show at once.
    std::optional<pfc::rigidbody::BodyConfig> body_config;
    if (!body_dynamics.empty()) {
      if (body_mesh_name.empty())
        throw UserError(
            fmt::format("--body-dynamics {} needs --body-mesh NAME: the body's `fix NAME all "
                        "mesh/surface/stress ...` of the LIGGGHTS script {}",
                        body_dynamics, script));
      body_config = pfc::rigidbody::load_body_config(body_dynamics);
    }
    pfc::dem::check_script(script, {coupling, entry.substeps});
    std::optional<pfc::dem::BodyMeshCommand> body_command;
    if (!body_mesh_name.empty()) {
      body_command = pfc::dem::find_body_mesh(script, body_mesh_name);
      report.body_mesh_lost = fmt::format(
          "the body mesh `{}` ({}, file {}) reached a face of the simulation box or beyond it, where LIGGGHTS loses "
          "mesh elements: make the box larger (the region of create_box in {}) or the mesh smaller, so that it "
          "lies inside the box with a margin wherever the body goes",
          body_mesh_name, body_command->where, body_command->stl, script);
    }
    const bool body_moves =
        std::find(report.needs.begin(), report.needs.end(), BodyKinematics::name) != report.needs.end();
    const bool body_forces =
        std::find(report.offers.begin(), report.offers.end(), ContactForces::name) != report.offers.end();
    if (body_moves && body_command && !body_command->mover.empty())
      throw UserError(fmt::format(
          "{}: the script moves the body mesh `{}` itself, but participant '{}' needs {} (the mesh follows the body): "
          "remove that move/mesh fix, or {} from the participant's needs in the case file for a mesh the script moves",
          body_command->mover, body_mesh_name, report.connect->participant, BodyKinematics::name,
          BodyKinematics::name));
    if (body_config && body_command && !body_command->mover.empty())
      throw UserError(
          fmt::format("{}: the script moves the body mesh `{}` itself, but --body-dynamics {} integrates "
                      "the body and moves its mesh: remove that move/mesh fix",
                      body_command->mover, body_mesh_name, body_dynamics));
    if (!check_only && !report.connect)
      throw UserError(
          fmt::format("the script {} passed the checks, but PFC_PARTICIPANT is not set: pfc-liggghts is a "
                      "participant of a coupled run, started by `pfc run CASE` from the case file; to "
                      "check a script alone, add --check",
                      script));

    // 2. LIGGGHTS runs the script (before connecting: a long setup counts against
    //    transport.connect_timeout, not the silence timeout of a window).
    mpi.init();
    report.activity = "while running the script " + script;
    g_liggghts_running = true;
    Liggghts lmp({script, log_file, screen});
    std::optional<pfc::dem::BodyWallMesh> body_mesh;
    if (body_command)
      body_mesh.emplace(lmp,
                        pfc::dem::BodyWallMesh::Context{report.connect ? report.connect->participant : "dem", script,
                                                        body_mesh_name, body_command->where, body_command->stl});
    if (check_only) {
      std::printf("pfc-liggghts: %s is ready for coupling (%s): DEM timestep %.9g s, %lld particles (max tag %d)\n",
                  script.c_str(), coupling_name.c_str(), lmp.timestep(), lmp.natoms(), lmp.max_tag());
      g_liggghts_running = false;
      return pfc::exit_code::kSuccess;
    }

    // 3. Connect, check the timestep against the window, couple.
    report.activity = "while connecting";
    report.participant = std::make_unique<Participant>(kRole, report.offers, report.needs, *report.connect);
    const int substeps = report.participant->welcome().substeps;
    if (body_config && substeps % body_chunk_steps != 0)
      throw UserError(fmt::format(
          "participant '{}': --body-chunk-steps {} does not divide the window's {} DEM steps: give a divisor of {}",
          report.participant->name(), body_chunk_steps, substeps, substeps));
    std::optional<pfc::dem::BodyCoupling> body;
    if (body_mesh)
      body.emplace(*body_mesh, pfc::dem::BodyCoupling::Options{
                                   body_moves, body_forces, body_pose_file == "none" ? std::string() : body_pose_file,
                                   body_config.has_value(), substeps, body_chunk_steps, lmp.timestep()});
    std::optional<pfc::dem::HostedBody> hosted;
    if (body_config)
      hosted.emplace(*body_config, *body,
                     std::find(report.needs.begin(), report.needs.end(), BodyTraction::name) != report.needs.end(),
                     body_chunk_steps, lmp.timestep());
    DemAdapter adapter(*report.participant, lmp, script, coupling, remove_outside, *report.connect, chunk_seconds,
                       timings_file == "none" ? std::string() : timings_file,
                       lost_particles == "warn" ? pfc::dem::LostParticles::warn : pfc::dem::LostParticles::stop,
                       max_speed, body_mesh ? &*body_mesh : nullptr, body ? &*body : nullptr,
                       hosted ? &*hosted : nullptr);
    adapter.check_timestep();
    adapter.run();
    g_liggghts_running = false;
    report.participant.reset();
    return pfc::exit_code::kSuccess;
  } catch (const pfc::client::RunStopped& e) {
    // The coupler ended the run and says why in its output: nothing to report back.
    g_liggghts_running = false;
    std::fprintf(stderr, "pfc-liggghts: %s\n", e.what());
    report.participant.reset();
    return pfc::exit_code::kRunStopped;
  } catch (const UserError& e) {
    g_liggghts_running = false;
    report_failure(e.what());
    return pfc::exit_code::kUserError;
  } catch (const std::exception& e) {
    // A bug, or a malformed message (pfc::client::MalformedMessage, already
    // reported: fail() sends once).
    g_liggghts_running = false;
    report_failure(fmt::format("internal error (a bug of pfc-liggghts; please report it): {}", e.what()));
    return pfc::exit_code::kInternalError;
  }
}
