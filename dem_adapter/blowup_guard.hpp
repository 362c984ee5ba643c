#pragma once
// A guard against growth that cannot be physical: the run stops with "unstable
// coupling" as soon as a particle moves faster than `max_speed`. The default is
// the speed that carries a particle across the whole DEM box (its largest
// extent) within one coupling window: far above every velocity scale of a case
// the coupling can resolve, since the fluid would not even see such a particle
// in two neighbouring cells of consecutive windows. A case that really has such
// speeds sets the limit (pfc-liggghts --max-speed). A run that diverges grows
// geometrically from window to window (explicit drag beyond its stability limit:
// by |1 - window/tau_p| per window), so it reaches the limit within a few
// windows, before its numbers become NaN.
#include <cstdint>
#include <string>

#include "liggghts_session.hpp"
#include "particle_ledger.hpp"
#include "pfc/protocol/end_report.hpp"

namespace pfc::dem {

class BlowupGuard {
 public:
  struct Context {
    std::string participant;
    std::string coupling;  // explicit | implicit, for the likely cause
    Liggghts::Box box;
    double window = 0;        // [s]
    double dem_timestep = 0;  // [s]
  };
  // max_speed [m/s]; 0: the default above.
  BlowupGuard(Context context, double max_speed);

  double max_speed() const { return max_speed_; }
  static double default_max_speed(const Liggghts::Box& box, double window);

  // The particles after window `sync_point`: throws UserError when one is too fast.
  void check(const StateRows& state, std::uint64_t sync_point, double time);

  // The largest speed of the run against the limit, for the run's summary.
  void add_to(protocol::EndReport& report) const;

 private:
  Context context_;
  double max_speed_;
  double fastest_ = 0;       // largest speed seen [m/s]
  double fastest_last_ = 0;  // largest speed of the previous window
};

}  // namespace pfc::dem
