// SPDX-License-Identifier: GPL-3.0-or-later
// Face values for the pressure-velocity coupling of model A, one formulation for a
// fluid whose resistance jumps from one cell to the next (the surface of a packed
// bed, the bottom of a bed on a distributor, a dense cluster in a fluidized bed)
// and for a resolved flow along a body's wall, with or without particles around.
//
// The cell law. With the drag implicit in U, each cell obeys (superficial
// velocity q = eps U)
//     q_c = a_c - K_c grad(p),   K = eps^2 rAU  [s],   a = eps HbyA + K g,
// and its resistance 1/K = A/eps^2 (A = 1/rAU, the momentum equation's diagonal)
// is the sum of two parts:
//     the particles' drag      R_p = Ksl/eps^2            (Ksl: UEqn.H's drag coefficient)
//     the fluid's own          R_0 = (A - Ksl)/eps^2      (inertia, viscosity, convection).
//
// Two limits, two right answers:
//  - Where the drag carries the resistance (a packed or fluidized bed), the cell
//    law is Darcy's: each cell is a uniform porous block, and the two half cells
//    on either side of a face are conductors in series (the same flux through
//    both, one face pressure). Across a jump of K (K_bed / K_free ~ 1e-3) the
//    linear interpolation of rAU and HbyA puts the face in the free cell and
//    loses the pressure drop of the bed's first and last half cells (a third of
//    Ergun's in cases/ergun_bed, README.md), and a Gauss cell
//    gradient built from linear face pressures gives the bed's edge cells 3/4 of
//    their pressure gradient, so their velocity decouples from the flux. In
//    series:
//      face conductance:  1/K_f = (d_c/K_c + d_n/K_n)/D       (d: centre-face distances, D = d_c + d_n)
//      driving flux:      drive_f = (d_c drive_c + d_n drive_n)/D,  drive = a/K = H/eps + g
//                         (reverse-linear: a cell's weight is its distance to the face)
//      face pressure:     p_f = (w K_c p_c + (1-w) K_n p_n + w (1-w) D (a_c - a_n).n)
//                               / (w K_c + (1-w) K_n)          (w: the owner's linear weight)
//  - Where the fluid's own terms carry it (a resolved wall, free gas), the flow
//    is resolved and the velocity varies between cells for reasons other than
//    K: the "same flux through both half cells" of the series model is then
//    false. Its face pressure adds w (1-w) D (a_c - a_n)/K, of order D^2 times
//    the curvature of HbyA, which doubled a resolved cube's drag
//    (cases/body_prescribed_motion/README.md), and the reverse-linear weights
//    are first order on a graded mesh (they raised the force on the sphere of
//    cases/sphere_sedimentation: docs/fluid-adapter.md). There pimpleFoam's
//    linear values are right.
//
// One formulation for both: each face takes the two parts of the resistance as
// each is right,
//     1/K_f = 1/linear(1/R_0) + reverseLinear(R_p)
// (the fluid's own conductance interpolated linearly, as pimpleFoam's rAU; the
// drag's resistance added over the two half cells in series), and with the
// face's drag share
//     beta = R_p,f / (R_p,f + R_s,f)     in [0, 1],
// R_s the steady part of the fluid's own resistance (viscous and convective
// diagonal, (A - A_ddt - Ksl)/eps^2, linearly interpolated), the flux without
// the pressure and the face pressure are the blends
//     q_f = K_f ((1 - beta) linear(a)/linear(K) + beta reverseLinear(drive)) . S_f
//     p_f = (1 - beta) linear(p) + beta (series face pressure above),
// q_f the flux without the pressure. Where beta = 0, K_f = linear(K) and q_f is
// the face value of the one field a, pimpleFoam's, not linear(K) linear(drive):
// a product of two interpolated factors changes when the whole flow is seen
// from a moving frame wherever K varies between cells. The factor K_f keeps the
// blend's linear part in scale where K jumps (at a bed's edge K_f is about
// twice the bed cell's K, linear(K) half the free cell's).
// The time derivative's diagonal A_ddt = eps/dt is left out of the share: it is
// balanced by its own old-time part in H, so it tells neither a resolved flow
// nor a porous one, and a share that counted it would make a steady bed's
// pressure drop depend on the time step (docs/fluid-adapter.md: counted, it
// cost cases/ergun_bed part of its pressure drop).
// Without particles (Ksl = 0, eps = 1, or a body in free gas) beta is 0 and every
// face value is pimpleFoam's linear one; in a packed bed, where the drag
// outweighs viscosity and convection by orders of magnitude, beta is close to 1
// and the values are the series ones; next to a body inside a bed each face
// takes what its cells' steady momentum balance is made of. The blend is linear
// in the drag's share of the resistance: no switch and no threshold.
//
// The cell pressure gradient is the Gauss sum of the p_f. Every face carries one
// pressure, so the pressure forces on the fluid (eps grad p) and on the particles
// ((1 - eps) grad p) still add up to the boundary pressures: momentum is
// conserved whatever beta is.
#ifndef pfcSeriesFaceInterpolation_H
#define pfcSeriesFaceInterpolation_H

#include "fvCFD.H"
#include "linear.H"
#include "reverseLinear.H"
#include "snGradScheme.H"

namespace Foam
{

// The face conductance K_f (see the top of this file) and, in dragShare, each
// face's share beta of its steady resistance that is the particles' drag.
// dragFraction is Ksl/A per cell (Ksl rAU: the drag's part of the momentum
// diagonal A), transientFraction A_ddt/A (the time derivative's part). On
// non-coupled boundary faces K_f is the boundary cell's K (the patch values of K
// may be anything) and beta that cell's share.
inline tmp<surfaceScalarField> faceConductance
(
    const volScalarField& K,
    const volScalarField& dragFraction,
    const volScalarField& transientFraction,
    surfaceScalarField& dragShare
)
{
    const fvMesh& mesh = K.mesh();
    // A cell all drag (dragFraction -> 1) has no own resistance to speak of; the
    // clip keeps 1/R_0 finite.
    const volScalarField xi("xi", min(max(dragFraction, scalar(0)), scalar(1) - 1e-9));
    const volScalarField steady("steady", max(1.0 - xi - transientFraction, scalar(0)));
    const volScalarField ownConductance("ownConductance", K/(1.0 - xi));   // 1/R_0 = eps^2/(A - Ksl)
    const volScalarField dragResistance("dragResistance", xi/K);           // R_p = Ksl/eps^2
    const volScalarField steadyResistance("steadyResistance", steady/K);   // R_s = (A - A_ddt - Ksl)/eps^2
    const surfaceScalarField Rpf(reverseLinear<scalar>(mesh).interpolate(dragResistance));
    const surfaceScalarField Rsf(linear<scalar>(mesh).interpolate(steadyResistance));
    tmp<surfaceScalarField> tKf
    (
        1.0/(1.0/linear<scalar>(mesh).interpolate(ownConductance) + Rpf)
    );
    surfaceScalarField& Kf = tKf.ref();
    Kf.rename("Kf");
    dragShare = Rpf/max(Rpf + Rsf, dimensionedScalar("small", Rpf.dimensions(), VSMALL));
    dragShare.rename("dragShare");
    const volScalarField cellShare("cellShare", xi/max(xi + steady, scalar(VSMALL)));
    surfaceScalarField::Boundary& Kfb = Kf.boundaryFieldRef();
    surfaceScalarField::Boundary& betab = dragShare.boundaryFieldRef();
    forAll(Kfb, patchi)
    {
        if (!K.boundaryField()[patchi].coupled())
        {
            Kfb[patchi] = K.boundaryField()[patchi].patchInternalField();
            betab[patchi] = cellShare.boundaryField()[patchi].patchInternalField();
        }
    }
    return tKf;
}

// The flux without the pressure [m3/s], K_f times the blend of the face's two
// driving terms: the linear one, linear(a) / linear(K) (a K-weighted mean of
// the cells' drive, so that where beta = 0, and K_f = linear(K), the flux is
// pimpleFoam's fvc::flux(a), a = eps HbyA + K g interpolated as one field), and
// the series one, reverseLinear(drive), drive = a/K = H/eps + g. Non-coupled
// boundary faces: the linear end is a's boundary value (U's conditions: the
// wall's velocity on a fixed-value patch), the series end the boundary cell's
// own drive (its half cell's Darcy law, which puts a bed's last half cell's
// pressure drop on an inlet's face pressure), except on symmetry and wedge
// planes, whose second half cell is the cell's mirror image: there both ends
// are a's boundary value, which has no normal part.
inline tmp<surfaceScalarField> faceFluxWithoutPressure
(
    const volVectorField& a,
    const volScalarField& K,
    const volVectorField& drive,
    const surfaceScalarField& Kf,
    const surfaceScalarField& dragShare
)
{
    const fvMesh& mesh = a.mesh();
    const surfaceScalarField linearFlux(fvc::flux(a));
    tmp<surfaceScalarField> tflux
    (
        Kf
       *(
            (1.0 - dragShare)*linearFlux/linearInterpolate(K)
          + dragShare*(reverseLinear<vector>(mesh).interpolate(drive) & mesh.Sf())
        )
    );
    surfaceScalarField::Boundary& fb = tflux.ref().boundaryFieldRef();
    forAll(fb, patchi)
    {
        if (a.boundaryField()[patchi].coupled())
        {
            continue;
        }
        const scalarField& linearEnd = linearFlux.boundaryField()[patchi];
        if (polyPatch::constraintType(mesh.boundary()[patchi].type()))
        {
            fb[patchi] = linearEnd;
        }
        else
        {
            const scalarField& beta = dragShare.boundaryField()[patchi];
            fb[patchi] =
                (1.0 - beta)*linearEnd
              + beta*Kf.boundaryField()[patchi]
               *(drive.boundaryField()[patchi].patchInternalField() & mesh.Sf().boundaryField()[patchi]);
        }
    }
    tflux.ref().rename("qWithoutPressure");
    return tflux;
}

// The face pressure seen by both cells when the flux through their half cells is
// the same (see the top of this file); a = eps HbyA + K g, superficial [m/s].
inline tmp<surfaceScalarField> seriesFacePressure
(
    const volScalarField& p,
    const volScalarField& K,
    const volVectorField& a
)
{
    const fvMesh& mesh = p.mesh();
    const surfaceScalarField& w = mesh.weights();
    const surfaceScalarField distance(1.0/mesh.deltaCoeffs());
    const surfaceVectorField normal(mesh.Sf()/mesh.magSf());
    // (a_n - a_c)/D, with the neighbour across coupled (cyclic, processor) patches.
    const surfaceVectorField jumpOfA
    (
        fv::snGradScheme<vector>::snGrad(a, tmp<surfaceScalarField>(mesh.deltaCoeffs()), "snGrad(a)")
    );
    return (linearInterpolate(K*p) - w*(1.0 - w)*sqr(distance)*(jumpOfA & normal))/linearInterpolate(K);
}

// One pressure per face: the linear face pressure blended with the series one by
// the face's drag share; on non-coupled boundary faces the boundary condition's.
inline tmp<surfaceScalarField> facePressure
(
    const volScalarField& p,
    const volScalarField& K,
    const volVectorField& a,
    const surfaceScalarField& dragShare
)
{
    tmp<surfaceScalarField> tpf
    (
        (1.0 - dragShare)*linearInterpolate(p) + dragShare*seriesFacePressure(p, K, a)
    );
    surfaceScalarField::Boundary& pfb = tpf.ref().boundaryFieldRef();
    forAll(pfb, patchi)
    {
        if (!p.boundaryField()[patchi].coupled())
        {
            pfb[patchi] = p.boundaryField()[patchi];
        }
    }
    tpf.ref().rename("pf");
    return tpf;
}

} // End namespace Foam

#endif
