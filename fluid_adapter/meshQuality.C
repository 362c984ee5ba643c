#include "meshQuality.H"

#include <fmt/format.h>

#include <cmath>

#include "pfc/core/user_error.hpp"
#include "mathematicalConstants.H"
#include "polyMeshTools.H"

namespace pfc::fluid {

MeshQuality::MeshQuality(const Foam::dictionary& couplingProperties) : file_(couplingProperties.name()) {
  const Foam::dictionary* limits = couplingProperties.findDict("meshQuality");
  if (!limits) return;
  max_non_orthogonality_ = limits->getOrDefault<Foam::scalar>("maxNonOrthogonality", max_non_orthogonality_);
  max_skewness_ = limits->getOrDefault<Foam::scalar>("maxSkewness", max_skewness_);
  min_volume_ = limits->getOrDefault<Foam::scalar>("minVolume", min_volume_);
  if (!(max_non_orthogonality_ > 0 && max_non_orthogonality_ <= 90))
    throw UserError(fmt::format("{}: meshQuality {{ maxNonOrthogonality {}; }} must lie in (0, 90] degrees",
                                file_, max_non_orthogonality_));
  if (!(max_skewness_ > 0))
    throw UserError(fmt::format("{}: meshQuality {{ maxSkewness {}; }} must be > 0", file_, max_skewness_));
  if (!(min_volume_ >= 0))
    throw UserError(fmt::format("{}: meshQuality {{ minVolume {}; }} must be >= 0 [m3]", file_, min_volume_));
}

const MeshQualityReport& MeshQuality::measure(const Foam::fvMesh& mesh) {
  // Internal faces and coupled boundary faces, as checkMesh measures them.
  const Foam::scalarField orthogonality(
      Foam::polyMeshTools::faceOrthogonality(mesh, mesh.faceAreas(), mesh.cellCentres()));
  const Foam::scalarField skewness(Foam::polyMeshTools::faceSkewness(mesh, mesh.points(), mesh.faceCentres(),
                                                                       mesh.faceAreas(), mesh.cellCentres()));
  const double minCos = Foam::returnReduce(orthogonality.size() ? Foam::min(orthogonality) : 1.0, Foam::minOp<double>());
  report_.max_non_orthogonality = std::acos(std::min(std::max(minCos, -1.0), 1.0)) * 180.0 / Foam::constant::mathematical::pi;
  report_.max_skewness = Foam::returnReduce(skewness.size() ? Foam::max(skewness) : 0.0, Foam::maxOp<double>());
  report_.min_volume = Foam::gMin(mesh.V().field());
  return report_;
}

void MeshQuality::check(std::uint64_t window, double time) const {
  const char* fix = "the body came too close to a wall for this mesh: raise freezeGap in the body dictionary, refine "
                    "the mesh between body and wall, or relax the limit";
  if (!(report_.min_volume > min_volume_))
    throw UserError(fmt::format("the fluid mesh's smallest cell volume {:.6g} m3 is not above the limit minVolume "
                                "{:.6g} ({}: meshQuality) at sync point {} (t = {:.6g} s); {}",
                                report_.min_volume, min_volume_, file_, window, time, fix));
  if (!(report_.max_non_orthogonality <= max_non_orthogonality_))
    throw UserError(fmt::format("the fluid mesh's non-orthogonality {:.4g} degrees passes the limit "
                                "maxNonOrthogonality {:.4g} ({}: meshQuality) at sync point {} (t = {:.6g} s); {}",
                                report_.max_non_orthogonality, max_non_orthogonality_, file_, window, time, fix));
  if (!(report_.max_skewness <= max_skewness_))
    throw UserError(fmt::format("the fluid mesh's skewness {:.4g} passes the limit maxSkewness {:.4g} ({}: "
                                "meshQuality) at sync point {} (t = {:.6g} s); {}",
                                report_.max_skewness, max_skewness_, file_, window, time, fix));
}

}  // namespace pfc::fluid
