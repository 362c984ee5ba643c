// The distributor plate's pressure condition: pfcDistributorPressure.H says what
// it models and why it is a mixed condition.
#include "pfcDistributorPressure.H"

#include "addToRunTimeSelectionTable.H"
#include "fvPatchFieldMapper.H"
#include "volFields.H"

#include <fmt/format.h>

#include "pfc/core/user_error.hpp"

void Foam::pfcDistributorPressureFvPatchScalarField::checkCoeffs() const
{
    const std::string where = fmt::format("{}: patch '{}' (type pfcDistributorPressure)",
                                          internalField().objectPath().c_str(), patch().name().c_str());
    if (!(meanVelocity_ > 0))
    {
        throw pfc::UserError(fmt::format(
            "{}: meanVelocity {} m/s must be positive (the mean superficial inflow through the plate)",
            where, meanVelocity_));
    }
    if (!(pressureDrop_ > 0))
    {
        throw pfc::UserError(fmt::format(
            "{}: pressureDrop {} m2/s2 must be positive (the plate's kinematic pressure drop p/rho at "
            "meanVelocity); for a plate that passes the same flow everywhere use a fixedValue U and a "
            "fixedFluxPressure p instead", where, pressureDrop_));
    }
}

Foam::pfcDistributorPressureFvPatchScalarField::pfcDistributorPressureFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(p, iF),
    meanVelocity_(0),
    pressureDrop_(0)
{}

Foam::pfcDistributorPressureFvPatchScalarField::pfcDistributorPressureFvPatchScalarField
(
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const dictionary& dict
)
:
    mixedFvPatchScalarField(p, iF),
    meanVelocity_(dict.get<scalar>("meanVelocity")),
    pressureDrop_(dict.get<scalar>("pressureDrop"))
{
    if (dict.found("value"))
    {
        fvPatchScalarField::operator=(scalarField("value", dict, p.size()));
    }
    else
    {
        fvPatchScalarField::operator=(patchInternalField());
    }
    // Until the first pressure equation gives the faces' fluxes: zero gradient.
    refValue() = *this;
    refGrad() = Zero;
    valueFraction() = Zero;
}

Foam::pfcDistributorPressureFvPatchScalarField::pfcDistributorPressureFvPatchScalarField
(
    const pfcDistributorPressureFvPatchScalarField& ptf,
    const fvPatch& p,
    const DimensionedField<scalar, volMesh>& iF,
    const fvPatchFieldMapper& mapper
)
:
    mixedFvPatchScalarField(ptf, p, iF, mapper),
    meanVelocity_(ptf.meanVelocity_),
    pressureDrop_(ptf.pressureDrop_)
{}

Foam::pfcDistributorPressureFvPatchScalarField::pfcDistributorPressureFvPatchScalarField
(
    const pfcDistributorPressureFvPatchScalarField& ptf
)
:
    pfcDistributorPressureFvPatchScalarField(ptf, ptf.internalField())
{}

Foam::pfcDistributorPressureFvPatchScalarField::pfcDistributorPressureFvPatchScalarField
(
    const pfcDistributorPressureFvPatchScalarField& ptf,
    const DimensionedField<scalar, volMesh>& iF
)
:
    mixedFvPatchScalarField(ptf, iF),
    meanVelocity_(ptf.meanVelocity_),
    pressureDrop_(ptf.pressureDrop_),
    fluxWithoutPressure_(ptf.fluxWithoutPressure_),
    conductance_(ptf.conductance_),
    fluxSet_(ptf.fluxSet_),
    plenumUsed_(ptf.plenumUsed_),
    plenumGiven_(ptf.plenumGiven_)
{}

void Foam::pfcDistributorPressureFvPatchScalarField::setFluxWithoutPressure
(
    const scalarField& flux,
    const scalarField& conductance
)
{
    fluxWithoutPressure_ = flux;
    conductance_ = conductance;
    fluxSet_ = true;
}

Foam::scalar Foam::pfcDistributorPressureFvPatchScalarField::plenumPressure() const
{
    const scalarField& magSf = patch().magSf();
    return gSum(magSf*(*this))/gSum(magSf) + pressureDrop_;
}

void Foam::pfcDistributorPressureFvPatchScalarField::usePlenum(const scalar plenum)
{
    plenumUsed_ = plenum;
    plenumGiven_ = true;
}

Foam::scalar Foam::pfcDistributorPressureFvPatchScalarField::meanInflow() const
{
    const scalarField& magSf = patch().magSf();
    return gSum(magSf*(plenumUsed_ - *this))/(resistance()*gSum(magSf));
}

Foam::scalar Foam::pfcDistributorPressureFvPatchScalarField::meanInflowError() const
{
    return fluxSet_ ? mag(meanInflow()/meanVelocity_ - 1) : 0;
}

Foam::pfcDistributorPressureFvPatchScalarField* Foam::distributorPlate(volScalarField& p)
{
    pfcDistributorPressureFvPatchScalarField* plate = nullptr;
    forAll(p.boundaryField(), patchi)
    {
        if (isA<pfcDistributorPressureFvPatchScalarField>(p.boundaryField()[patchi]))
        {
            if (plate)
            {
                throw pfc::UserError(fmt::format(
                    "{}: patches '{}' and '{}' are both pfcDistributorPressure; one distributor plate per mesh "
                    "(each plate's plenum pressure is solved with the pressure): join them in one patch",
                    p.objectPath().c_str(), plate->patch().name().c_str(), p.mesh().boundary()[patchi].name().c_str()));
            }
            plate = &refCast<pfcDistributorPressureFvPatchScalarField>(p.boundaryFieldRef()[patchi]);
        }
    }
    return plate;
}

void Foam::pfcDistributorPressureFvPatchScalarField::updateCoeffs()
{
    if (updated())
    {
        return;
    }
    // The faces' fluxes come from pEqn.H, after pfcFluidFoam has checked the
    // coefficients (checkCoeffs): until then, zero gradient.
    if (fluxSet_)
    {
        // Face flux (outward) q* - a (p_f - p_c) = -u_f |S| with
        // u_f = (p_plenum - p_f)/R: p_f = f refValue + (1 - f) p_c with
        // f = b/(a + b), a = K_f |S| deltaCoeff, b = |S|/R, and
        // refValue = p_plenum + R q*/|S|.
        const scalar R = resistance();
        const scalarField& magSf = patch().magSf();
        const scalarField a(conductance_*magSf*patch().deltaCoeffs());
        const scalarField b(magSf/R);
        valueFraction() = b/(a + b);
        if (!plenumGiven_)
        {
            plenumUsed_ = plenumPressure();
        }
        plenumGiven_ = false;
        refValue() = plenumUsed_ + R*fluxWithoutPressure_/magSf;
        refGrad() = Zero;
    }
    mixedFvPatchScalarField::updateCoeffs();
}

void Foam::pfcDistributorPressureFvPatchScalarField::write(Ostream& os) const
{
    fvPatchScalarField::write(os);
    os.writeEntry("meanVelocity", meanVelocity_);
    os.writeEntry("pressureDrop", pressureDrop_);
    writeEntry("value", os);
}

namespace Foam
{
    makePatchTypeField(fvPatchScalarField, pfcDistributorPressureFvPatchScalarField);
}
