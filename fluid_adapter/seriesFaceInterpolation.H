// SPDX-License-Identifier: GPL-3.0-or-later
// Face values for the pressure-velocity coupling of a fluid whose resistance
// jumps from one cell to the next: the surface of a packed bed, the bottom of a
// bed on a distributor, a dense cluster in a fluidized bed.
//
// Why: with the drag implicit in U, each cell obeys (superficial velocity q = eps U)
//     q_c = a_c - K_c grad(p),   K = eps^2 rAU  [s],   a = eps HbyA + K g,
// a conductance law. Across a face between two cells of very different K
// (K_bed / K_free ~ 1e-3) the usual linear interpolation of rAU and HbyA puts
// the face in the free cell: the pressure drop across the bed's first and last
// half cells is lost (27-39% of Ergun's pressure drop in cases/ergun_bed with 4
// cells over the bed height), and the Gauss cell gradient, built from linear face
// pressures, gives the bed's edge cells 3/4 of their pressure gradient and the
// free cells next to them 1/4 they cannot balance, so the cell velocity there
// decouples from the flux.
//
// Treating the two half cells on either side of a face as conductors in series
// (the same flux through both, one face pressure) gives
//   - the face conductance: 1/K_f = (d_c/K_c + d_n/K_n)/D  (seriesConductance),
//   - the face flux:  q_f = K_f (drive_f . S_f - snGrad(p) |S_f|) with the driving
//     term drive = a/K = H/eps + g interpolated with the same series weights
//     (reverse-linear: the weight of a cell is its distance to the face),
//   - the face pressure, unique for both cells (consistentFacePressure):
//       p_f = (w K_c p_c + (1-w) K_n p_n + w (1-w) D (a_c - a_n) . n) / (w K_c + (1-w) K_n)
//     with the linear weight w of the owner and D the centre-to-centre distance.
// The cell pressure gradient is then the Gauss sum of these face pressures. It
// equals the linear one inside a uniform region, so nothing changes away from
// jumps, and because every face carries one pressure, the pressure forces on the
// fluid (eps grad p) and on the particles ((1 - eps) grad p) add up to the
// boundary pressures exactly: momentum is conserved.
#ifndef pfcSeriesFaceInterpolation_H
#define pfcSeriesFaceInterpolation_H

#include "fvCFD.H"
#include "linear.H"
#include "reverseLinear.H"
#include "snGradScheme.H"

namespace Foam
{

// Face conductance of two half cells in series; on non-coupled boundary faces the
// conductance of the boundary cell (the patch values of K may be anything).
// inSeries false: linear interpolation, pimpleFoam's, for a fluid without
// particles (no resistance jumps): the series weights are reverse-linear, first
// order on a graded mesh, and on the graded O-grid of a resolved body they
// changed its force by tens of percent in a transient.
inline tmp<surfaceScalarField> seriesConductance(const volScalarField& K, const bool inSeries = true)
{
    const volScalarField resistance("resistance", 1.0/K);
    tmp<surfaceScalarField> tKf
    (
        inSeries
      ? 1.0/reverseLinear<scalar>(K.mesh()).interpolate(resistance)
      : linear<scalar>(K.mesh()).interpolate(K)
    );
    surfaceScalarField& Kf = tKf.ref();
    Kf.rename("Kf");
    surfaceScalarField::Boundary& Kfb = Kf.boundaryFieldRef();
    forAll(Kfb, patchi)
    {
        if (!K.boundaryField()[patchi].coupled())
        {
            Kfb[patchi] = K.boundaryField()[patchi].patchInternalField();
        }
    }
    return tKf;
}

// The driving term a/K of each cell interpolated to the faces with the weights of
// two conductors in series (reverse-linear), as a flux: drive_f . S_f [m4/s2].
// inSeries false: linear weights (see seriesConductance).
inline tmp<surfaceScalarField> seriesDriveFlux(const volVectorField& drive, const bool inSeries = true)
{
    const fvMesh& mesh = drive.mesh();
    tmp<surfaceScalarField> tflux
    (
        (
            inSeries
          ? reverseLinear<vector>(mesh).interpolate(drive)
          : linear<vector>(mesh).interpolate(drive)
        ) & mesh.Sf()
    );
    surfaceScalarField::Boundary& fb = tflux.ref().boundaryFieldRef();
    forAll(fb, patchi)
    {
        if (!drive.boundaryField()[patchi].coupled())
        {
            fb[patchi] = drive.boundaryField()[patchi].patchInternalField() & mesh.Sf().boundaryField()[patchi];
        }
    }
    return tflux;
}

// The face pressure seen by both cells when the flux through their half cells is
// the same (see the top of this file); a = eps HbyA + K g, superficial [m/s].
inline tmp<surfaceScalarField> consistentFacePressure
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
    tmp<surfaceScalarField> tpf
    (
        (linearInterpolate(K*p) - w*(1.0 - w)*sqr(distance)*(jumpOfA & normal))/linearInterpolate(K)
    );
    // Non-coupled boundary faces: the boundary condition's pressure.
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
