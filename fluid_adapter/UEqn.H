// Momentum, model A (paper eq. 2) per unit fluid density, U interstitial:
//   d(eps U)/dt + div(phi U) = -eps grad p + div(eps nu grad U) + eps g - (Ksl U - KslUp)
// The particle drag is implicit in U (Ksl), which keeps dense beds stable. On a
// moving mesh phi is the flux relative to the faces' motion (pEqn.H).
fvVectorMatrix UEqn
(
    fvm::ddt(voidfraction, U) + fvm::div(phi, U)
  - fvm::Sp(fvc::ddt(voidfraction) + fvc::div(phi), U)
  - fvm::laplacian(voidfraction*nu, U)
  - fvc::div(voidfraction*nu*dev2(T(fvc::grad(U))))
  + fvm::Sp(Ksl, U)
 ==
    KslUp
);
UEqn.relax();

if (pimple.momentumPredictor())
{
    // gradp: the Gauss gradient of the one pressure per face (pEqn.H,
    // seriesFaceInterpolation.H), the one the corrector and the particles use.
    pfc::fluid::checkLinearSolve(solve(UEqn == voidfraction*(g - gradp)), w.index, runTime.value());
}
