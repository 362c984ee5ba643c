#pragma once
// Quality of the fluid mesh, measured each window (the mesh may move) and
// checked against limits (constant/couplingProperties, dictionary
// meshQuality), so that a mesh squeezed too far stops the run with a message
// naming the limit instead of producing a NaN field. The measures are those
// of OpenFOAM's checkMesh (polyMeshTools): non-orthogonality [degrees],
// skewness, and the smallest cell volume [m3].
#include <cstdint>
#include <string>

#include "fvCFD.H"

namespace pfc::fluid {

struct MeshQualityReport {
  double max_non_orthogonality = 0;  // [degrees]
  double max_skewness = 0;
  double min_volume = 0;  // [m3]
};

class MeshQuality {
 public:
  // Limits: meshQuality { maxNonOrthogonality 80; maxSkewness 8; minVolume 0; }
  // (these are the defaults).
  MeshQuality(const Foam::dictionary& couplingProperties);

  // Measures the mesh as it is now.
  const MeshQualityReport& measure(const Foam::fvMesh& mesh);
  const MeshQualityReport& report() const { return report_; }

  // A UserError naming the limit passed, its value and the sync point.
  void check(std::uint64_t window, double time) const;

 private:
  std::string file_;
  double max_non_orthogonality_ = 80, max_skewness_ = 8, min_volume_ = 0;
  MeshQualityReport report_;
};

}  // namespace pfc::fluid
