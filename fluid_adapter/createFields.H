// Fields of the volume-averaged fluid (model A). p is kinematic (p/rho_f).
Info<< "Reading transportProperties\n" << endl;
IOdictionary transportProperties
(
    IOobject("transportProperties", runTime.constant(), mesh, IOobject::MUST_READ, IOobject::NO_WRITE)
);
const dimensionedScalar nu("nu", dimViscosity, transportProperties);   // kinematic viscosity [m2/s]
const dimensionedScalar rhoFluid("rho", dimDensity, transportProperties);

Info<< "Reading couplingProperties\n" << endl;
IOdictionary couplingProperties
(
    IOobject("couplingProperties", runTime.constant(), mesh, IOobject::MUST_READ, IOobject::NO_WRITE)
);

#include "readGravitationalAcceleration.H"

volVectorField U
(
    IOobject("U", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

volScalarField p
(
    IOobject("p", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE),
    mesh
);

// Fluid volume fraction epsilon (1 without particles). Without a 0/voidfraction
// file: fixedValue 1 on open patches (inlets, outlets: gas enters free of
// particles, so a fixed inlet velocity is the superficial one) and zeroGradient
// on walls. A 0/voidfraction file of the case overrides this.
wordList voidfractionPatchTypes(mesh.boundary().size(), zeroGradientFvPatchScalarField::typeName);
forAll(mesh.boundary(), patchi)
{
    const word& type = mesh.boundary()[patchi].type();
    if (type == "patch")
    {
        voidfractionPatchTypes[patchi] = fixedValueFvPatchScalarField::typeName;
    }
    else if (polyPatch::constraintType(type))
    {
        voidfractionPatchTypes[patchi] = type;    // cyclic, empty, symmetry, ...
    }
}
IOobject voidfractionHeader("voidfraction", runTime.timeName(), mesh, IOobject::MUST_READ, IOobject::AUTO_WRITE);
volScalarField voidfraction
(
    voidfractionHeader.typeHeaderOk<volScalarField>(true)
  ? volScalarField(voidfractionHeader, mesh)
  : volScalarField
    (
        IOobject("voidfraction", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
        mesh,
        dimensionedScalar("one", dimless, 1.0),
        voidfractionPatchTypes
    )
);
surfaceScalarField voidfractionf("voidfractionf", fvc::interpolate(voidfraction));

// Superficial face flux: epsilon_f (U_f . S_f).
surfaceScalarField phi
(
    IOobject("phi", runTime.timeName(), mesh, IOobject::READ_IF_PRESENT, IOobject::AUTO_WRITE),
    voidfractionf*(fvc::interpolate(U) & mesh.Sf())
);

// Interstitial face flux phi/eps_f; its old value feeds the transient Rhie-Chow
// correction (ddtCorr), without which the velocity decouples from the flux and
// oscillates cell to cell when the inflow changes.
surfaceScalarField phiI("phiI", phi/voidfractionf);

// Semi-implicit momentum source S_p/rho_f = Ksl U - KslUp [eq. 11, per unit mass of fluid]:
// Ksl = sum over the cell's particles of w Ksl_p / (rho_f V) [1/s].
volScalarField Ksl
(
    IOobject("Ksl", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    mesh,
    dimensionedScalar(dimless/dimTime, Zero),
    zeroGradientFvPatchScalarField::typeName
);
volVectorField KslUp
(
    IOobject("KslUp", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::AUTO_WRITE),
    mesh,
    dimensionedVector(dimAcceleration, Zero),
    zeroGradientFvPatchVectorField::typeName
);

// Cell pressure gradient (kinematic) from one consistent pressure per face
// (seriesFaceInterpolation.H); the momentum equation and the particles'
// pressure-gradient force (eq. 7) both use it.
volVectorField gradp
(
    IOobject("gradp", runTime.timeName(), mesh, IOobject::NO_READ, IOobject::NO_WRITE),
    fvc::grad(p),
    zeroGradientFvPatchVectorField::typeName
);

label pRefCell = 0;
scalar pRefValue = 0.0;
setRefCell(p, pimple.dict(), pRefCell, pRefValue);
mesh.setFluxRequired(p.name());
