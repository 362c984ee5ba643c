#pragma once
// How a particle's volume is shared among fluid cells (void fraction models).
// A model gives, for one particle, the cells it occupies and the weight of
// each (weights add up to 1). The same weights carry the particle's drag back
// to the fluid, so the momentum given to the fluid is exactly minus the force
// sent to the DEM (Newton's third law, to round-off).
// Selected by name (couplingProperties: voidFractionModel) from the registry in
// voidFractionModel.C: centre, divided, gaussian.
#include <memory>
#include <string>
#include <vector>

#include "fvMesh.H"

namespace pfc::fluid {

struct CellWeight {
  Foam::label cell;
  double weight;
};

class VoidFractionModel {
 public:
  virtual ~VoidFractionModel() = default;
  virtual std::string name() const = 0;
  // Cells and weights of a particle at x [m] of radius r [m] whose centre lies in
  // `cell`. Appends to `out`; weights add up to 1.
  virtual void distribute(const Foam::point& x, double r, Foam::label cell, std::vector<CellWeight>& out) const = 0;
};

// Throws pfc::UserError naming the key and the known models.
std::unique_ptr<VoidFractionModel> make_void_fraction_model(const std::string& name, const Foam::fvMesh& mesh,
                                                            const Foam::dictionary& dict);
std::vector<std::string> void_fraction_model_names();

}  // namespace pfc::fluid
