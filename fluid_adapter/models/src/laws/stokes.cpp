// Stokes drag of a single sphere: Ksl = 3 pi mu d. No dependence on the slip
// or on eps. The reference the other laws reduce to (Re -> 0, eps -> 1).
#include "pfc/models/drag_law.hpp"

namespace pfc::models {
namespace {

constexpr const char* kName = "stokes";

class Stokes final : public DragLaw {
 public:
  std::string_view name() const override { return kName; }

 protected:
  double compute_ksl(const DragInput& in) const override { return stokes_ksl(in.mu_f, in.d_p); }
};

}  // namespace

DragLawInfo stokes_drag_law() {
  return {kName, "Stokes (1851), single sphere, creeping flow Re << 1; no voidage dependence; reference",
          [] { return std::make_unique<Stokes>(); }};
}

}  // namespace pfc::models
