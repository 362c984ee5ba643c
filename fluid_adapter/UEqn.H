// Momentum, model A (paper eq. 2) per unit fluid density, U interstitial:
//   d(eps U)/dt + div(phi U) = -eps grad p + div(eps nu grad U) + eps g - (Ksl U - KslUp)
// The particle drag is implicit in U (Ksl), which keeps dense beds stable.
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

volScalarField rAU(1.0/UEqn.A());
// Face value of 1/A: the inverse of the interpolated A (a harmonic mean of rAU). In a
// packed bed A is dominated by the drag, and flow through two cells in series sees
// the mean of their resistances; the linear mean of rAU would take the mean of their
// conductances and gave an Ergun bed 30% too little pressure drop.
surfaceScalarField rAUf("rAUf", 1.0/fvc::interpolate(UEqn.A()));
// eps g as a face flux of the interstitial velocity.
surfaceScalarField phiForces("phiForces", rAUf*voidfractionf*(g & mesh.Sf()));

if (pimple.momentumPredictor())
{
    solve
    (
        UEqn
     ==
        fvc::reconstruct(voidfractionf*((g & mesh.Sf()) - fvc::snGrad(p)*mesh.magSf()))
    );
}
