// gaussian: the particle volume is spread over the cells around it with a
// Gaussian kernel of bandwidth b (couplingProperties: gaussianBandwidth [m],
// default 3 particle diameters... set it to a few cell sizes of the coarsest
// region that matters), truncated at 3 b. It works when cells are smaller
// than particles (boundary layers near a body), like SediFoam's diffusion-based
// coarse graining, which solves a diffusion equation whose solution on an
// unbounded mesh is this kernel; here the weights of each particle are known
// explicitly, so drag goes back to the fluid with the same weights and Newton's
// third law holds to round-off. Near walls the kernel is cut by the domain and
// renormalised, so no volume leaves the fluid.
#include <cmath>

#include "HashSet.H"
#include "voidFractionModel.H"

namespace pfc::fluid {
namespace {

class GaussianVoidFraction final : public VoidFractionModel {
 public:
  GaussianVoidFraction(const Foam::fvMesh& mesh, double bandwidth) : mesh_(mesh), b_(bandwidth) {}
  std::string name() const override { return "gaussian"; }

  void distribute(const Foam::point& x, double r, Foam::label cell, std::vector<CellWeight>& out) const override {
    const double b = b_ > 0 ? b_ : 6 * r;  // default: three diameters
    const double cutoff2 = 9 * b * b;
    const Foam::vectorField& C = mesh_.cellCentres();
    const Foam::scalarField& V = mesh_.cellVolumes();
    // Breadth-first walk over face neighbours while cell centres stay within 3 b.
    Foam::labelHashSet seen;
    std::vector<Foam::label> front{cell};
    seen.insert(cell);
    const std::size_t first = out.size();
    double total = 0;
    while (!front.empty()) {
      std::vector<Foam::label> next;
      for (const Foam::label c : front) {
        const double d2 = Foam::magSqr(C[c] - x);
        const double w = V[c] * std::exp(-d2 / (2 * b * b));
        out.push_back({c, w});
        total += w;
        for (const Foam::label n : mesh_.cellCells()[c])
          if (!seen.found(n) && Foam::magSqr(C[n] - x) <= cutoff2) {
            seen.insert(n);
            next.push_back(n);
          }
      }
      front.swap(next);
    }
    for (std::size_t k = first; k < out.size(); ++k) out[k].weight /= total;
  }

 private:
  const Foam::fvMesh& mesh_;
  double b_;
};
}  // namespace

std::unique_ptr<VoidFractionModel> make_gaussian_void_fraction(const Foam::fvMesh& mesh, const Foam::dictionary& dict) {
  return std::make_unique<GaussianVoidFraction>(mesh, dict.getOrDefault<Foam::scalar>("gaussianBandwidth", 0));
}
}  // namespace pfc::fluid
