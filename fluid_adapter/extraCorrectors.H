#pragma once
// PISO correctors beyond fvSolution's nCorrectors while a step is not converged.
//
//   PIMPLE { nCorrectors 2; maxCorrectors 6; correctorTolerance 5e-3; }
//
// After its nCorrectors, a step goes on correcting while the last corrector's
// first pressure solve started at an initial residual above correctorTolerance
// (the pressure still moved by more than that going into it), up to
// maxCorrectors in all. Most steps of a case converge within nCorrectors and
// cost no more; the few that do not (cells with Courant numbers far above 1,
// such as those squeezed between a body and a wall) get more. Without
// maxCorrectors every step does nCorrectors, as pimpleFoam.
//
// Plain C++ (no OpenFOAM types): the rule and its input errors read on their own.
#include <string>

namespace pfc::fluid {

class ExtraCorrectors {
 public:
  // `max_correctors` < 0 and `tolerance` < 0: not given. Throws a UserError
  // naming `file` and the key for a combination that cannot be honoured.
  ExtraCorrectors(int n_correctors, int max_correctors, double tolerance, const std::string& file);

  // One more corrector after `done` correctors, the last of which started at
  // `residual`?
  bool another(int done, double residual) const { return done < max_ && residual > tolerance_; }
  bool enabled() const { return max_ > n_; }
  int max() const { return max_; }
  double tolerance() const { return tolerance_; }

 private:
  int n_ = 1;
  int max_ = 1;
  double tolerance_ = 0;
};

}  // namespace pfc::fluid
