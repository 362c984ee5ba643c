#include "pfc/rigidbody/received_forces.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::rigidbody {

Wrench wrench_from_field(const double* d, std::uint64_t count, const char* field, std::uint64_t sync_point) {
  using protocol::fields::BodyTraction;  // contact_forces has the same columns
  if (count != BodyTraction::width)
    throw UserError(
        fmt::format("sync point {}: field {} has {} values, not {} (Fx Fy Fz Tx Ty Tz): its producer "
                    "does not follow protocols/fields.md",
                    sync_point, field, count, BodyTraction::width));
  for (std::size_t i = 0; i < BodyTraction::width; ++i)
    if (!std::isfinite(d[i]))
      throw UserError(fmt::format(
          "sync point {}: field {} holds a non-finite value ({} = {}): its producer's solution diverged; see its "
          "log for the first bad step",
          sync_point, field, BodyTraction::columns[i], d[i]));
  Wrench w;
  w.force = Vector3d(d[BodyTraction::Fx], d[BodyTraction::Fy], d[BodyTraction::Fz]);
  w.torque = Vector3d(d[BodyTraction::Tx], d[BodyTraction::Ty], d[BodyTraction::Tz]);
  return w;
}

}  // namespace pfc::rigidbody
