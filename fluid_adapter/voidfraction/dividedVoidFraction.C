// divided: the particle volume is split into equal parts at satellite points
// (the centre and points on two spheres inside the particle), each given to the
// cell that holds it. Smooth as particles cross faces; still assumes cells
// larger than particles.
#include <cmath>

#include "voidFractionModel.H"

namespace pfc::fluid {
namespace {

// Satellite points as fractions of the radius: the centre, 6 axis points and 8
// diagonal points at 0.6 r (about the centroid radius of the outer shells of
// equal volume), 15 points of equal weight.
std::vector<Foam::vector> satellite_offsets() {
  std::vector<Foam::vector> pts{Foam::vector(0, 0, 0)};
  const double a = 0.6;
  for (int d = 0; d < 3; ++d)
    for (int s : {-1, 1}) {
      Foam::vector v(0, 0, 0);
      v[d] = s * a;
      pts.push_back(v);
    }
  const double b = a / std::sqrt(3.0);
  for (int i : {-1, 1})
    for (int j : {-1, 1})
      for (int k : {-1, 1}) pts.push_back(Foam::vector(i * b, j * b, k * b));
  return pts;
}

class DividedVoidFraction final : public VoidFractionModel {
 public:
  explicit DividedVoidFraction(const Foam::fvMesh& mesh) : mesh_(mesh), offsets_(satellite_offsets()) {}
  std::string name() const override { return "divided"; }
  void distribute(const Foam::point& x, double r, Foam::label cell, std::vector<CellWeight>& out) const override {
    const double w = 1.0 / offsets_.size();
    const std::size_t first = out.size();
    for (const auto& o : offsets_) {
      const Foam::point p = x + r * o;
      Foam::label c = cell;
      if (!mesh_.pointInCell(p, c)) {
        c = -1;
        for (const Foam::label n : mesh_.cellCells()[cell])
          if (mesh_.pointInCell(p, n)) {
            c = n;
            break;
          }
        if (c < 0) c = mesh_.findCell(p);
        if (c < 0) c = cell;  // outside the mesh (near a wall): keep the volume in the centre's cell
      }
      bool merged = false;
      for (std::size_t k = first; k < out.size(); ++k)
        if (out[k].cell == c) {
          out[k].weight += w;
          merged = true;
          break;
        }
      if (!merged) out.push_back({c, w});
    }
  }

 private:
  const Foam::fvMesh& mesh_;
  std::vector<Foam::vector> offsets_;
};
}  // namespace

std::unique_ptr<VoidFractionModel> make_divided_void_fraction(const Foam::fvMesh& mesh, const Foam::dictionary&) {
  return std::make_unique<DividedVoidFraction>(mesh);
}
}  // namespace pfc::fluid
