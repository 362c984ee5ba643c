// The motion solver pfcBodyStretch (pfcBodyStretch.H), registered with
// OpenFOAM's run-time selection of motion solvers: dynamicMotionSolverFvMesh
// finds it by the name in constant/dynamicMeshDict.
#include "pfcBodyStretch.H"

#include "addToRunTimeSelectionTable.H"
#include "dynamicMotionSolverFvMesh.H"
#include "fvMesh.H"

namespace Foam
{
    defineTypeNameAndDebug(pfcBodyStretch, 0);
    addToRunTimeSelectionTable(motionSolver, pfcBodyStretch, dictionary);
}

namespace
{

const char* const axisName[3] = {"x", "y", "z"};

// One coordinate of the map: X moves by d inside [a, b] and by a share of d
// falling linearly to 0 at lo and at hi outside it.
inline Foam::scalar stretch
(
    const Foam::scalar X,
    const Foam::scalar lo,
    const Foam::scalar a,
    const Foam::scalar b,
    const Foam::scalar hi,
    const Foam::scalar d
)
{
    if (d == 0)
    {
        return X;
    }
    if (X < a)
    {
        return X + d*(X - lo)/(a - lo);
    }
    if (X > b)
    {
        return X + d*(hi - X)/(hi - b);
    }
    return X + d;
}

} // namespace


Foam::pfcBodyStretch::pfcBodyStretch
(
    const polyMesh& mesh,
    const IOdictionary& dict
)
:
    points0MotionSolver(mesh, dict, typeName),
    patchID_(-1),
    domain_(points0_, true),
    body_(),
    rigidMargin_(coeffDict().getOrDefault<scalar>("rigidMargin", 0)),
    rigid_(),
    touchesLow_(false),
    touchesHigh_(false),
    displacement_(Zero)
{
    if (rigidMargin_ < 0)
    {
        FatalIOErrorInFunction(coeffDict())
            << "pfcBodyStretchCoeffs: rigidMargin " << rigidMargin_
            << " is negative; give the distance [m] around the body's box "
            << "that moves rigidly with it (0: the body's box only)"
            << exit(FatalIOError);
    }
}


Foam::pfcBodyStretch* Foam::pfcBodyStretch::of(fvMesh& mesh)
{
    auto* moving = dynamic_cast<dynamicMotionSolverFvMesh*>(&mesh);
    if (!moving)
    {
        return nullptr;
    }
    // dynamicMotionSolverFvMesh gives its motion solver const only; the
    // displacement is the one thing the application sets on it.
    return const_cast<pfcBodyStretch*>
    (
        dynamic_cast<const pfcBodyStretch*>(&moving->motion())
    );
}


void Foam::pfcBodyStretch::attach(const label patchID)
{
    patchID_ = patchID;
    const labelList& meshPoints = mesh().boundaryMesh()[patchID].meshPoints();
    body_ = boundBox(pointField(points0_, meshPoints), true);
    const scalar tol = relativeTolerance_*domain_.mag();
    for (direction i = 0; i < 3; ++i)
    {
        touchesLow_[i] = body_.min()[i] - domain_.min()[i] <= tol;
        touchesHigh_[i] = domain_.max()[i] - body_.max()[i] <= tol;
    }
    rigid_ = body_;
    for (direction i = 0; i < 3; ++i)
    {
        if (movable(i))
        {
            rigid_.min()[i] -= rigidMargin_;
            rigid_.max()[i] += rigidMargin_;
        }
    }
    word where;
    const scalar g = rigidGap(Zero, where);
    if (g <= tol)
    {
        FatalIOErrorInFunction(coeffDict())
            << "pfcBodyStretchCoeffs: rigidMargin " << rigidMargin_
            << " m around the body patch "
            << mesh().boundaryMesh()[patchID].name() << " reaches the domain's "
            << where << " face at start; give a margin smaller than the "
            << "body's distance to the walls" << exit(FatalIOError);
    }
    displacement_ = Zero;
}


Foam::scalar Foam::pfcBodyStretch::gap(const vector& d, word& where) const
{
    return boxGap(body_, d, where);
}


Foam::scalar Foam::pfcBodyStretch::rigidGap(const vector& d, word& where) const
{
    return boxGap(rigid_, d, where);
}


Foam::scalar Foam::pfcBodyStretch::boxGap
(
    const boundBox& box,
    const vector& d,
    word& where
) const
{
    scalar smallest = GREAT;
    where = "none";
    for (direction i = 0; i < 3; ++i)
    {
        if (!movable(i))
        {
            continue;
        }
        const scalar low = box.min()[i] + d[i] - domain_.min()[i];
        const scalar high = domain_.max()[i] - box.max()[i] - d[i];
        if (low < smallest)
        {
            smallest = low;
            where = word(axisName[i]) + " min";
        }
        if (high < smallest)
        {
            smallest = high;
            where = word(axisName[i]) + " max";
        }
    }
    return smallest;
}


void Foam::pfcBodyStretch::setDisplacement(const vector& d)
{
    if (!attached())
    {
        FatalErrorInFunction
            << "pfcBodyStretch: no body patch attached before the first "
            << "displacement" << exit(FatalError);
    }
    const scalar tol = relativeTolerance_*domain_.mag();
    for (direction i = 0; i < 3; ++i)
    {
        if (!movable(i) && mag(d[i]) > tol)
        {
            FatalErrorInFunction
                << "pfcBodyStretch: the body patch "
                << mesh().boundaryMesh()[patchID_].name()
                << " reaches the domain's " << axisName[i]
                << (touchesLow_[i] ? " min" : " max")
                << " face (a symmetry plane through the body), so it cannot "
                << "move along " << axisName[i] << ", but its displacement "
                << "there is " << d[i] << " m" << exit(FatalError);
        }
    }
    word where;
    const scalar g = rigidGap(d, where);
    if (g <= 0)
    {
        FatalErrorInFunction
            << "pfcBodyStretch: a displacement " << d << " puts the body's "
            << "rigid box " << -g << " m beyond the domain's " << where
            << " face; the mesh would invert" << exit(FatalError);
    }
    displacement_ = d;
    for (direction i = 0; i < 3; ++i)
    {
        if (!movable(i))
        {
            displacement_[i] = 0;
        }
    }
}


Foam::tmp<Foam::pointField> Foam::pfcBodyStretch::curPoints() const
{
    tmp<pointField> tpoints(new pointField(points0_));
    pointField& points = tpoints.ref();
    for (direction i = 0; i < 3; ++i)
    {
        const scalar d = displacement_[i];
        if (d == 0)
        {
            continue;
        }
        const scalar lo = domain_.min()[i];
        const scalar a = rigid_.min()[i];
        const scalar b = rigid_.max()[i];
        const scalar hi = domain_.max()[i];
        forAll(points, pointi)
        {
            points[pointi][i] = stretch(points0_[pointi][i], lo, a, b, hi, d);
        }
    }
    return tpoints;
}
