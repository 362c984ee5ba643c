// SPDX-License-Identifier: GPL-3.0-or-later
// Stops the run when a linear solve of pfcFluidFoam diverges. OpenFOAM goes on
// after a solver that ends with a residual of 1e47; the field turns NaN a few
// steps later and the run then stops elsewhere under another name (a body's
// instability guard blaming the body's density, the DEM's blow-up guard). A
// diverged solve is a setting to change (the solver in system/fvSolution, the
// time step, the mesh), so it is a user error naming the field, the solver and
// the sync point.
#ifndef pfcLinearSolveCheck_H
#define pfcLinearSolveCheck_H

#include <cmath>
#include <cstdint>
#include <string>

#include <fmt/format.h>

#include "SolverPerformance.H"
#include "pfc/core/user_error.hpp"

namespace pfc::fluid {

// Diverged: a final residual that is not finite or above 1 (OpenFOAM's
// residuals are normalised: 1 is the size of the equation's right-hand side).
template<class Type>
void checkLinearSolve(const Foam::SolverPerformance<Type>& performance, std::uint64_t syncPoint, double time)
{
    const double finalResidual = Foam::cmptMax(performance.finalResidual());
    if (std::isfinite(finalResidual) && finalResidual <= 1) return;
    throw pfc::UserError(fmt::format(
        "the linear solve of {} diverged at sync point {} (t = {:.6g} s): solver {} ended with residual {:.3g} "
        "(started at {:.3g}); in the fluid case's system/fvSolution choose a more robust solver for {} (for U: "
        "PBiCGStab with preconditioner DILU; for p: GAMG or PCG with DIC), or shorten the window, or check the "
        "mesh quality in postProcessing/pfc/monitors.csv",
        performance.fieldName(), syncPoint, time, performance.solverName(), finalResidual,
        static_cast<double>(Foam::cmptMax(performance.initialResidual())), performance.fieldName()));
}

}  // namespace pfc::fluid

#endif
