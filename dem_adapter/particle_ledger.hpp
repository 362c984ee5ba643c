#pragma once
// Which particles the DEM has from window to window, so that none vanishes
// unnoticed. LIGGGHTS deletes a particle that crosses a non-periodic boundary
// (and fixes may delete particles) without telling its caller; with `thermo_modify
// lost ignore` it does not even warn. The ledger compares the particles of each
// particle_state with those of the previous one (the first: the particles at
// connect): new tags are insertions by the script, tags the fluid asked to
// remove (particle_removals) are removals on request, and any other tag that is
// gone is a lost particle. Lost particles stop the run (a user error naming tag,
// last position and velocity, the sync point and the likely cause) or, with
// --lost-particles warn, give a warning per window and a count in the run's summary.
//
// Not seen: a particle inserted and lost within the same window (it is in no
// particle_state), and a lost tag that LIGGGHTS gives again to a particle it
// inserts in the same window (tags of new particles follow the largest in use).
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "liggghts_session.hpp"
#include "pfc/protocol/end_report.hpp"

namespace pfc::dem {

enum class LostParticles { stop, warn };

// A particle_state array [N, width] (columns: pfc/protocol/fields.hpp, ParticleState).
struct StateRows {
  const double* values = nullptr;
  std::size_t rows = 0;
  std::size_t width = 0;
  const double* row(std::size_t i) const { return values + i * width; }
};

class ParticleLedger {
 public:
  struct Context {
    std::string participant;  // for messages
    std::string script;       // the LIGGGHTS script, for messages
    Liggghts::Box box;        // the DEM box
    double window = 0;        // coupling window [s]
  };
  ParticleLedger(Context context, LostParticles policy) : context_(std::move(context)), policy_(policy) {}

  // The particles at connect, before the first window.
  void start(const StateRows& state);
  // Tags deleted on request (particle_removals) before this window's steps.
  void removed_on_request(const std::vector<int>& tags);
  // The particles after the steps of window `sync_point` (starting at `time`):
  // counts insertions, and throws UserError (stop) or warns about lost particles.
  void update(const StateRows& state, std::uint64_t sync_point, double time);

  std::uint64_t at_start() const { return at_start_; }
  std::uint64_t inserted() const { return inserted_; }
  std::uint64_t removed() const { return removed_; }
  std::uint64_t lost() const { return lost_; }
  // Counters for the run's summary, and a warning if particles were lost.
  void add_to(protocol::EndReport& report) const;

 private:
  struct Last {
    double x[3], v[3];
  };
  static Last last_of(const double* row);  // a particle_state row's position and velocity
  std::string describe_lost(const std::vector<std::pair<int, Last>>& gone, std::uint64_t sync_point, double time) const;

  Context context_;
  LostParticles policy_;
  std::unordered_map<int, Last> last_;  // tag -> state in the last particle_state
  std::vector<int> removed_this_window_;
  std::uint64_t at_start_ = 0, inserted_ = 0, removed_ = 0, lost_ = 0, now_ = 0;
  std::uint64_t windows_with_losses_ = 0, first_loss_window_ = 0;
  int first_lost_tag_ = 0;
};

}  // namespace pfc::dem
