#include "extraCorrectors.H"

#include <fmt/format.h>

#include "pfc/core/user_error.hpp"

namespace pfc::fluid {

ExtraCorrectors::ExtraCorrectors(const int n_correctors, const int max_correctors, const double tolerance,
                                 const std::string& file)
    : n_(n_correctors), max_(max_correctors < 0 ? n_correctors : max_correctors), tolerance_(tolerance) {
  if (max_correctors >= 0 && max_correctors < n_correctors)
    throw UserError(fmt::format("{}: PIMPLE maxCorrectors {} is fewer than nCorrectors {}; give maxCorrectors at "
                                "least nCorrectors (the correctors every step does), or leave it out",
                                file, max_correctors, n_correctors));
  if (max_ > n_ && !(tolerance > 0))
    throw UserError(fmt::format("{}: PIMPLE maxCorrectors {} without a correctorTolerance above 0; give the "
                                "pressure residual below which a step needs no more correctors, e.g. "
                                "correctorTolerance 5e-3;",
                                file, max_));
  if (tolerance >= 0 && max_ == n_)
    throw UserError(fmt::format("{}: PIMPLE correctorTolerance {:g} without maxCorrectors above nCorrectors {}: "
                                "it would do nothing; give maxCorrectors, e.g. maxCorrectors {};",
                                file, tolerance, n_, 3 * n_));
}

}  // namespace pfc::fluid
