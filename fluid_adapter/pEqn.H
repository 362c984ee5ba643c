// Pressure, model A: continuity d(eps)/dt + div(eps_f phi_i) = 0 with the
// interstitial flux phi_i = phiHbyA - eps_f rAU_f snGrad(p) |S_f|.
volVectorField HbyA(constrainHbyA(rAU*UEqn.H(), U, p));
surfaceScalarField phiHbyA("phiHbyA", fvc::flux(HbyA) + voidfractionf*rAUf*fvc::ddtCorr(U, phiI));

// Closed domains: balance the boundary flux before the body force enters it
// (the gravity flux on walls is carried by the pressure, not by the velocity).
if (p.needReference())
{
    adjustPhi(phiHbyA, U, p);
}
phiHbyA += phiForces;

// Diffusivity of the interstitial flux: eps_f rAU_f.
surfaceScalarField Dp("Dp", voidfractionf*rAUf);
constrainPressure(p, U, phiHbyA, Dp);

while (pimple.correctNonOrthogonal())
{
    fvScalarMatrix pEqn
    (
        fvm::laplacian(voidfractionf*Dp, p)
     ==
        fvc::ddt(voidfraction) + fvc::div(voidfractionf*phiHbyA)
    );
    pEqn.setReference(pRefCell, pRefValue);
    pressureResidual = pEqn.solve().initialResidual();

    if (pimple.finalNonOrthogonalIter())
    {
        phiI = phiHbyA - pEqn.flux()/voidfractionf;
        phi = voidfractionf*phiI;                            // superficial
        p.relax();
        U = HbyA + rAU*fvc::reconstruct((phiForces - pEqn.flux()/voidfractionf)/rAUf);
        U.correctBoundaryConditions();
    }
}
