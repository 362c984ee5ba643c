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
surfaceScalarField rAUf("rAUf", fvc::interpolate(rAU));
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
