#pragma once
// The fluid's force and torque on a body for one coupling window, as both
// body integrators take it (pfc-rigidbody, and pfc-liggghts hosting the body).
#include <cstdint>
#include <optional>

#include "pfc/rigidbody/body_simulation.hpp"
#include "pfc/rigidbody/instability_guard.hpp"

namespace pfc::rigidbody {

// The received body_traction, or, in the start-up window (none received yet),
// the wrench that holds the body: a body released in a fluid at rest feels the
// fluid's pressure at once, so a window of free fall without it would be an
// impulsive start (the fluid's history force remembers it for the rest of the
// run). The guard checks the acceleration it gives (a user error naming
// `window` when the added-mass instability sets in).
Wrench window_fluid_wrench(const BodySimulation& body, const std::optional<Wrench>& received, InstabilityGuard& guard,
                           std::uint64_t window);

}  // namespace pfc::rigidbody
