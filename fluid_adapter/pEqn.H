// Pressure, model A: continuity d(eps)/dt + div(q - eps_f meshPhi) = 0 for the
// superficial face flux q = q*_f - K_f snGrad(p) |S_f|, K = eps^2 rAU, q* the
// flux without the pressure (q is the absolute flux; on a moving mesh the continuity
// holds for its part relative to the faces' motion, meshPhi = swept volume/dt),
// with face values that are those of two half cells in series where the drag
// carries the resistance (seriesFaceInterpolation.H), so that the pressure drop
// across the edge of a packed bed is not lost and the cell velocity (which the
// drag uses) stays equal to the flux there, and pimpleFoam's linear ones where
// the fluid's own terms do (a resolved body's wall).
volScalarField rAU(1.0/UEqn.A());
const volVectorField H(UEqn.H());
volVectorField HbyA(constrainHbyA(rAU*H, U, p));
const volScalarField K("K", sqr(voidfraction)*rAU);      // superficial conductance [s]
// The face values: linear where the fluid's own terms carry the cells' resistance
// (a resolved wall, free gas, no particles), in series where the particles' drag
// does (a bed and its edges), blended per face by the drag's share of the face's
// resistance (seriesFaceInterpolation.H): Ksl rAU is the drag's part of the
// momentum diagonal, and the time derivative's part is left out of that share.
surfaceScalarField dragShare("dragShare", mesh.magSf()*dimensionedScalar(dimless/dimArea, Zero));
const surfaceScalarField Kf
(
    faceConductance(K, Ksl*rAU, fvm::ddt(voidfraction, U)().A()*rAU, dragShare)
);

// The transient Rhie-Chow term (ddtCorr) of the flux without the pressure,
// without which the velocity oscillates cell to cell when the inflow changes.
// On a moving mesh it compares face velocities (Uf), since last step's fluxes
// crossed faces of another size.
const surfaceScalarField ddtCorrFlux(Kf*(Uf.valid() ? fvc::ddtCorr(U, Uf()) : fvc::ddtCorr(U, phiI)));

// The flux without the pressure: pimpleFoam's, the face value of a = eps HbyA
// + K g (the cell's superficial velocity without its pressure gradient), where
// the drag carries no share of the resistance (no particles, free gas, a
// resolved wall), the series K_f (drive_f . S_f) where it carries all of it
// (seriesFaceInterpolation.H).
surfaceScalarField qHbyA
(
    "qHbyA",
    faceFluxWithoutPressure(voidfraction*HbyA + K*g, K, H/voidfraction + g, Kf, dragShare) + ddtCorrFlux
);

// Patches with a given velocity (inlets, no-slip walls) or a given normal velocity
// (slip walls) take their superficial flux eps_b U_b . S_b: a fixedFluxPressure
// patch gets the gradient that delivers it, which is also the face pressure the
// first cell sees (gravity at walls, the bed on an inlet); on other patches with
// a fixed velocity the flux is set.
auto givenFlux = [&](const label patchi)
{
    return tmp<scalarField>
    (
        voidfraction.boundaryField()[patchi]*(U.boundaryField()[patchi] & mesh.Sf().boundaryField()[patchi])
    );
};
// A distributor plate (pfcDistributorPressure) is not: its flux follows the face
// pressure, in the pressure equation itself, from the flux without the pressure
// and the conductance it is given here (its U, the plate's mean inflow, is the
// momentum equation's alone).
auto fluxIsGiven = [&](const label patchi)
{
    return !U.boundaryField()[patchi].coupled()
        && !isA<pfcDistributorPressureFvPatchScalarField>(p.boundaryField()[patchi])
        && (U.boundaryField()[patchi].fixesValue() || isA<fixedFluxPressureFvPatchScalarField>(p.boundaryField()[patchi]));
};
if (plate)   // pfcFluidFoam.C: the one distributor plate, or none
{
    const label platei = plate->patch().index();
    plate->setFluxWithoutPressure(qHbyA.boundaryField()[platei], Kf.boundaryField()[platei]);
}
forAll(U.boundaryField(), patchi)
{
    if (!fluxIsGiven(patchi))
    {
        continue;
    }
    const scalarField given(givenFlux(patchi));
    const scalarField& magSfb = mesh.magSf().boundaryField()[patchi];
    fvPatchScalarField& pb = p.boundaryFieldRef()[patchi];
    if (isA<fixedFluxPressureFvPatchScalarField>(pb))
    {
        refCast<fixedFluxPressureFvPatchScalarField>(pb).updateSnGrad
        (
            (qHbyA.boundaryField()[patchi] - given)/(magSfb*Kf.boundaryField()[patchi])
        );
    }
    else
    {
        qHbyA.boundaryFieldRef()[patchi] = given + Kf.boundaryField()[patchi]*pb.snGrad()*magSfb;
    }
}

// Closed domains: the boundary fluxes must balance for the pressure to exist.
// adjustPhi checks the patches whose flux is given against the others, so it sees
// the given fluxes (on fixedFluxPressure patches qHbyA still holds the part the
// pressure gradient takes away), and scales the outflow of the other patches.
if (p.needReference())
{
    surfaceScalarField qBalanced("qBalanced", qHbyA);
    forAll(U.boundaryField(), patchi)
    {
        if (fluxIsGiven(patchi))
        {
            qBalanced.boundaryFieldRef()[patchi] = givenFlux(patchi);
        }
    }
    adjustPhi(qBalanced, U, p);
    forAll(U.boundaryField(), patchi)
    {
        if (!U.boundaryField()[patchi].coupled() && !fluxIsGiven(patchi))
        {
            qHbyA.boundaryFieldRef()[patchi] = qBalanced.boundaryField()[patchi];
        }
    }
}

while (pimple.correctNonOrthogonal())
{
    volScalarField continuitySource(fvc::ddt(voidfraction) + fvc::div(qHbyA));
    if (mesh.moving())
    {
        continuitySource -= fvc::div(voidfractionf*mesh.phi());
    }
    fvScalarMatrix pEqn
    (
        fvm::laplacian(Kf, p)
     ==
        continuitySource
    );
    pEqn.setReference(pRefCell, pRefValue);
    const SolverPerformance<scalar> pressureSolve(pEqn.solve());
    pfc::fluid::checkLinearSolve(pressureSolve, w.index, runTime.value());
    pressureResidual = pressureSolve.initialResidual();
    if (pimple.corrNonOrtho() == 1)
    {
        correctorResidual = pressureSolve.initialResidual();   // this corrector's first solve
    }

    if (pimple.finalNonOrthogonalIter())
    {
        surfaceScalarField pressureFlux(pEqn.flux());
        // A distributor plate's plenum pressure P: p and the fluxes are affine in
        // it (the plate's reference values), so a second solution with P raised
        // by pressureDrop gives the combination that passes meanVelocity exactly
        // (pfcDistributorPressure.H).
        if (plate)
        {
            const scalar plenum1 = plate->plenumUsed();
            const scalar inflow1 = plate->meanInflow();
            const volScalarField p1("p1", p);
            plate->usePlenum(plenum1 + plate->pressureDrop());
            fvScalarMatrix pEqn2
            (
                fvm::laplacian(Kf, p)
             ==
                continuitySource
            );
            pEqn2.setReference(pRefCell, pRefValue);
            pfc::fluid::checkLinearSolve(pEqn2.solve(), w.index, runTime.value());
            const scalar inflow2 = plate->meanInflow();
            // On a converged step a higher plenum pressure passes more gas. When it
            // does not, the step's solution has diverged (seen at Courant numbers
            // near 90 in cells squeezed under a body): a setting to change, not a bug.
            if (!(inflow2 - inflow1 > SMALL*plate->meanVelocity()))
            {
                throw pfc::UserError(fmt::format(
                    "the fluid's solution diverged at sync point {} (t = {:.6g} s): on the distributor plate '{}' "
                    "a plenum pressure raised from {:.6g} to {:.6g} m2/s2 passed {:.6g} m/s instead of more than "
                    "{:.6g} m/s; postProcessing/pfc/monitors.csv has the windows before (max_courant, "
                    "p_corrector_residual): raise nCorrectors (or maxCorrectors) in system/fvSolution, or shorten "
                    "the window", w.index, runTime.value(), plate->patch().name().c_str(), plenum1,
                    plenum1 + plate->pressureDrop(), inflow2, inflow1));
            }
            const scalar lambda = (plate->meanVelocity() - inflow1)/(inflow2 - inflow1);
            pressureFlux += lambda*(pEqn2.flux() - pressureFlux);
            p == p1 + lambda*(p - p1);
            plate->usePlenum(plenum1 + lambda*plate->pressureDrop());
        }
        phi = qHbyA - pressureFlux;                          // superficial
        phiI = phi/voidfractionf;                            // interstitial
        p.relax();
        // The cell pressure gradient from the one pressure per face, linear or in
        // series by the face's drag share (without particles: the Gauss gradient
        // of the linear face pressure, pimpleFoam's); the velocity obeys its
        // cell's momentum equation with it.
        gradp = fvc::surfaceIntegrate
        (
            facePressure(p, K, voidfraction*HbyA + K*g, dragShare)*mesh.Sf()
        );
        gradp.correctBoundaryConditions();
        U = HbyA + rAU*voidfraction*(g - gradp);
        U.correctBoundaryConditions();
        if (Uf.valid())
        {
            // The face velocity: interpolated, with its normal part from the flux.
            surfaceVectorField& UfNow = Uf.ref();
            UfNow = fvc::interpolate(U);
            const surfaceVectorField normal(mesh.Sf()/mesh.magSf());
            UfNow += normal*(phiI/mesh.magSf() - (normal & UfNow));
        }
        if (mesh.moving())
        {
            // Relative to the mesh motion, as the momentum equation convects with
            // it and the continuity error is measured with it.
            phi -= voidfractionf*mesh.phi();
        }
    }
}
