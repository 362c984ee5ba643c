/*---------------------------------------------------------------------------*\
pfcBodyStretch: the motion solver of a mesh that carries one rigid body
(constant/dynamicMeshDict: dynamicFvMesh dynamicMotionSolverFvMesh;
motionSolver pfcBodyStretch;). See docs/moving-body-mesh.md.

Every mesh point moves by a separable piecewise-linear map of its reference
position X (points0): in each coordinate direction i, with the domain's
reference bounding box [lo, hi] and the body patch's reference bounding box
[a, b], and the body's displacement d_i,
    X in [lo, a]:  x = X + d_i (X - lo)/(a - lo)
    X in [a, b]:   x = X + d_i                    (moves rigidly with the body)
    X in [b, hi]:  x = X + d_i (hi - X)/(hi - b)
The map is monotone in each direction as long as the displaced body box stays
strictly inside the domain box, so no cell inverts: the cells between the body
and a wall squeeze (or stretch) uniformly, down to any gap. Points on a domain
face keep their normal coordinate, so the walls do not move. A direction in
which the body box touches the domain box (a symmetry plane through the body,
or the empty direction of a 2D mesh) cannot move: its displacement must be 0.

The body's box grown by rigidMargin moves rigidly (its margin holds an
O-grid undeformed). With marginSqueezeGap s > 0, once the margin on one side
of the body would come within s of a wall, the margin and the cells beyond it
squeeze together in proportion: for a body gap G below M + s the margin there
is M G/(M + s) and the cells beyond it G s/(M + s), so the body itself can
reach gaps below rigidMargin.

The displacement comes from the application (setDisplacement); rotation is
not done by the mesh (docs/moving-body-mesh.md says why and what that means).
\*---------------------------------------------------------------------------*/

#ifndef pfcBodyStretch_H
#define pfcBodyStretch_H

#include "points0MotionSolver.H"
#include "boundBox.H"
#include "FixedList.H"

namespace Foam
{

class fvMesh;

class pfcBodyStretch
:
    public points0MotionSolver
{
    // The body patch, -1 until attach()
    label patchID_;

    // Reference bounding boxes (of points0): the whole mesh and the body patch
    boundBox domain_;
    boundBox body_;

    // The box that moves rigidly with the body is the body's box grown by
    // rigidMargin (pfcBodyStretchCoeffs) along the directions it may move.
    // A margin that holds the body-fitted cells around the body (an O-grid)
    // keeps them undeformed: only the cells between this box and the walls
    // stretch or squeeze, which on a Cartesian background stay orthogonal.
    scalar rigidMargin_;

    // Below this distance of the rigid box to a wall, the margin on that
    // side squeezes with the cells beyond it (0: it never squeezes)
    scalar marginSqueezeGap_;

    // Per direction: the body box reaches the domain box's low/high face
    FixedList<bool, 3> touchesLow_;
    FixedList<bool, 3> touchesHigh_;

    // The body's current displacement from its reference position [m]
    vector displacement_;

    // The smallest distance to the domain's faces, over the movable
    // directions, of the body's box displaced by d, or of its rigid box
    // (each side's margin, squeezed or not, nearer the wall)
    scalar smallestGap(const vector& d, const bool rigidBox, word& where) const;

    // The margin kept on one side of the body when the body's box is `bodyGap`
    // from the wall on that side (rigidMargin, or less once squeezed)
    scalar sideMargin(const scalar bodyGap) const;

    // Relative tolerance on the domain size for "touches" and for d = 0
    static constexpr scalar relativeTolerance_ = 1e-9;

public:

    TypeName("pfcBodyStretch");

    pfcBodyStretch(const polyMesh& mesh, const IOdictionary& dict);

    virtual ~pfcBodyStretch() = default;

    //- The motion solver of this mesh when it is a pfcBodyStretch, else null
    static pfcBodyStretch* of(fvMesh& mesh);

    //- Takes the body's reference box from the reference points of this patch
    void attach(const label patchID);

    bool attached() const
    {
        return patchID_ >= 0;
    }

    const boundBox& referenceDomain() const
    {
        return domain_;
    }

    const boundBox& referenceBody() const
    {
        return body_;
    }

    //- Can the body move along direction i (its box touches neither face)?
    bool movable(const direction i) const
    {
        return !touchesLow_[i] && !touchesHigh_[i];
    }

    //- The smallest distance, over the movable directions, between the body's
    //  box displaced by d and the domain's faces [m]; `where` names the face
    //  (e.g. "z min"). GREAT when no direction moves.
    scalar gap(const vector& d, word& where) const;

    //- As gap(), for the box that moves rigidly (the body's box grown by
    //  its margin, squeezed near a wall when marginSqueezeGap > 0): the mesh
    //  can follow the body while this stays positive.
    scalar rigidGap(const vector& d, word& where) const;

    //- d with each movable component limited so that, along it, the body's
    //  box and the rigid box both keep at least minGap from the walls (the
    //  map is separable: each direction is limited on its own). `where`
    //  names the last face limited ("none": d is returned unchanged). The
    //  limits never exclude the reference pose d = 0.
    vector limitToGap(const vector& d, const scalar minGap, word& where) const;

    //- The displacement of the next mesh update. A component along a
    //  direction that cannot move, or one that puts the body box on or
    //  beyond a domain face, is a FatalError naming it (the application
    //  checks both first and holds the pose instead).
    void setDisplacement(const vector& d);

    const vector& displacement() const
    {
        return displacement_;
    }

    //- The mesh points for the current displacement
    virtual tmp<pointField> curPoints() const;

    //- Nothing to solve: the map is explicit
    virtual void solve()
    {}
};

} // End namespace Foam

#endif
