#include "pfc/rigidbody/window_fluid_wrench.hpp"

namespace pfc::rigidbody {

Wrench window_fluid_wrench(const BodySimulation& body, const std::optional<Wrench>& received, InstabilityGuard& guard,
                           std::uint64_t window) {
  const Wrench fluid = received ? *received : body.fluid_holding_the_body();
  guard.check(window, body.fluid_acceleration(fluid));
  return fluid;
}

}  // namespace pfc::rigidbody
