/*---------------------------------------------------------------------------*\
pfcDistributorPressure: the pressure condition of an inlet fed through a
distributor plate from a plenum (0/p: type pfcDistributorPressure;). See
docs/fluid-adapter.md "Distributor plate".

A real bed is blown from a plenum through a plate with a pressure drop, so a
patch of the plate under a blockage (a packed layer, a body lying on it) passes
less gas and the rest more. The plate here is linear: the superficial velocity
through each face is
    u_f = meanVelocity + (p_plenum - p_f)/R,    R = pressureDrop/meanVelocity,
with p_f the face pressure on the bed's side and pressureDrop the plate's
kinematic pressure drop (p/rho, m2/s2) at meanVelocity (m/s). The plenum's
pressure is the patch's mean face pressure plus pressureDrop, so the patch
passes meanVelocity times its area whatever the bed does.

The law is taken implicitly in the pressure equation: with the face's flux
without the pressure q* and conductance K_f (pEqn.H sets them through
setFluxWithoutPressure), the face flux q* - K_f |S| d (p_f - p_c) equals the
plate's -u_f |S|, which makes p_f a blend of the cell's pressure and a
reference value (a mixed condition). The plenum pressure is exact too: p is
affine in it, so pEqn.H solves for two plenum pressures and combines them
(usePlenum, meanInflow). U on the patch is a fixedValue of the mean inflow, which
only the momentum equation takes in (docs/fluid-adapter.md says why); the
solver refuses other pairings.
\*---------------------------------------------------------------------------*/

#ifndef pfcDistributorPressure_H
#define pfcDistributorPressure_H

#include "mixedFvPatchFields.H"
#include "volFields.H"

namespace Foam
{

class pfcDistributorPressureFvPatchScalarField
:
    public mixedFvPatchScalarField
{
    scalar meanVelocity_;       // superficial inflow, area mean [m/s]
    scalar pressureDrop_;       // plate's kinematic pressure drop at meanVelocity [m2/s2]
    scalarField fluxWithoutPressure_;   // q* on the patch faces, outward [m3/s]
    scalarField conductance_;           // K_f on the patch faces [s]
    bool fluxSet_ = false;
    scalar plenumUsed_ = 0;             // the plenum pressure of the last coefficients
    bool plenumGiven_ = false;          // the next coefficients take plenumUsed_

    //- R = pressureDrop/meanVelocity [m/s]: the plate's kinematic pressure drop per velocity.
    scalar resistance() const { return pressureDrop_/meanVelocity_; }

    //- The plenum's kinematic pressure from the face pressures: their mean plus
    //  pressureDrop (what the coefficients take unless usePlenum gave one).
    scalar plenumPressure() const;

public:
    TypeName("pfcDistributorPressure");

    pfcDistributorPressureFvPatchScalarField(const fvPatch&, const DimensionedField<scalar, volMesh>&);
    pfcDistributorPressureFvPatchScalarField
    (
        const fvPatch&, const DimensionedField<scalar, volMesh>&, const dictionary&
    );
    pfcDistributorPressureFvPatchScalarField
    (
        const pfcDistributorPressureFvPatchScalarField&,
        const fvPatch&,
        const DimensionedField<scalar, volMesh>&,
        const fvPatchFieldMapper&
    );
    pfcDistributorPressureFvPatchScalarField(const pfcDistributorPressureFvPatchScalarField&);
    pfcDistributorPressureFvPatchScalarField
    (
        const pfcDistributorPressureFvPatchScalarField&, const DimensionedField<scalar, volMesh>&
    );

    virtual tmp<fvPatchScalarField> clone() const
    {
        return tmp<fvPatchScalarField>(new pfcDistributorPressureFvPatchScalarField(*this));
    }
    virtual tmp<fvPatchScalarField> clone(const DimensionedField<scalar, volMesh>& iF) const
    {
        return tmp<fvPatchScalarField>(new pfcDistributorPressureFvPatchScalarField(*this, iF));
    }

    //- A user error (pfc::UserError naming 0/p, the patch and the key) unless
    //  meanVelocity and pressureDrop are positive; pfcFluidFoam calls it
    //  before the first window, where its errors reach the coupler.
    void checkCoeffs() const;

    scalar meanVelocity() const { return meanVelocity_; }
    scalar pressureDrop() const { return pressureDrop_; }

    //- The faces' flux without the pressure and their conductance, before each
    //  pressure solve (pEqn.H).
    void setFluxWithoutPressure(const scalarField& flux, const scalarField& conductance);

    //- The plenum pressure of the current coefficients.
    scalar plenumUsed() const { return plenumUsed_; }

    //- The next coefficients take this plenum pressure, and the inflow below
    //  is measured against it from now on: pEqn.H solves p for two of them and
    //  combines the two solutions to the one that passes meanVelocity (p is
    //  affine in the plenum pressure).
    void usePlenum(scalar plenum);

    //- The mean superficial inflow through the patch [m/s] of the current face
    //  pressures under plenumUsed().
    scalar meanInflow() const;

    //- |meanInflow()/meanVelocity - 1|; 0 before the first pressure solution.
    scalar meanInflowError() const;

    virtual void updateCoeffs();
    virtual void write(Ostream&) const;
};

//- The one pfcDistributorPressure patch of p, or nullptr without one (more
//  than one is a user error at start-up: their plenum pressures would couple).
pfcDistributorPressureFvPatchScalarField* distributorPlate(volScalarField& p);

} // End namespace Foam

#endif
