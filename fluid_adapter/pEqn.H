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
        // The cell velocity is reconstructed from the conservative superficial flux and
        // divided by the cell's eps, so eps U carries the flux exactly.
        // The usual HbyA + rAU*reconstruct(...) keeps an odd-even mode of HbyA that the
        // flux cannot see; across a bed surface, where rAU jumps by the implicit drag,
        // it grew until the layer averages of eps U were -100%..+180% off the inflow of
        // an Ergun bed and the drag 30% low. The reconstruction is exact for uniform flow.
        U = fvc::reconstruct(phi)/voidfraction;
        U.correctBoundaryConditions();
    }
}
