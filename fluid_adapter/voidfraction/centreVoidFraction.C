// centre: the whole particle volume goes to the cell holding its centre.
// Cheap and exact when cells are several particle diameters wide; noisy when
// particles cross cell faces, wrong when cells are smaller than particles.
#include "voidFractionModel.H"

namespace pfc::fluid {
namespace {
class CentreVoidFraction final : public VoidFractionModel {
 public:
  std::string name() const override { return "centre"; }
  void distribute(const Foam::point&, double, Foam::label cell, std::vector<CellWeight>& out) const override {
    out.push_back({cell, 1.0});
  }
};
}  // namespace

std::unique_ptr<VoidFractionModel> make_centre_void_fraction(const Foam::fvMesh&, const Foam::dictionary&) {
  return std::make_unique<CentreVoidFraction>();
}
}  // namespace pfc::fluid
