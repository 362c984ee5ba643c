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

// One side of one coordinate of the map: a point at reference distance
// `s` >= 0 from the wall (the wall at 0) moves to distance s' such that the
// reference rigid-box edge at distance `edge` (= body edge - margin) goes to
// `edge1` and the body's edge at `body` goes to `body1`, linearly between.
inline Foam::scalar squeezeSide
(
    const Foam::scalar s,
    const Foam::scalar edge,
    const Foam::scalar body,
    const Foam::scalar edge1,
    const Foam::scalar body1
)
{
    if (s <= edge)
    {
        return s*edge1/edge;
    }
    if (s < body)
    {
        return edge1 + (s - edge)*(body1 - edge1)/(body - edge);
    }
    return s + (body1 - body);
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
    marginSqueezeGap_
    (
        coeffDict().getOrDefault<scalar>("marginSqueezeGap", 0)
    ),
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
    if (marginSqueezeGap_ < 0)
    {
        FatalIOErrorInFunction(coeffDict())
            << "pfcBodyStretchCoeffs: marginSqueezeGap " << marginSqueezeGap_
            << " is negative; give the distance [m] of the rigid box to a "
            << "wall below which its margin squeezes (0: it never does)"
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
    // The rigid box's distance to the walls at start, its margin whole.
    word where;
    const scalar g = gap(Zero, where) - rigidMargin_;
    if (g <= tol)
    {
        FatalIOErrorInFunction(coeffDict())
            << "pfcBodyStretchCoeffs: rigidMargin " << rigidMargin_
            << " m around the body patch "
            << mesh().boundaryMesh()[patchID].name() << " reaches the domain's "
            << where << " face at start; give a margin smaller than the "
            << "body's distance to the walls" << exit(FatalIOError);
    }
    if (marginSqueezeGap_ > 0 && g < marginSqueezeGap_)
    {
        FatalIOErrorInFunction(coeffDict())
            << "pfcBodyStretchCoeffs: marginSqueezeGap " << marginSqueezeGap_
            << " m is more than the rigid box's distance " << g
            << " m to the domain's " << where << " face at start (the mesh "
            << "would not be its reference at t = 0); give a smaller "
            << "marginSqueezeGap" << exit(FatalIOError);
    }
    displacement_ = Zero;
}


Foam::scalar Foam::pfcBodyStretch::gap(const vector& d, word& where) const
{
    return smallestGap(d, false, where);
}


Foam::scalar Foam::pfcBodyStretch::sideMargin(const scalar bodyGap) const
{
    if (marginSqueezeGap_ <= 0 || bodyGap >= rigidMargin_ + marginSqueezeGap_)
    {
        return rigidMargin_;
    }
    return rigidMargin_*max(bodyGap, scalar(0))/(rigidMargin_ + marginSqueezeGap_);
}


Foam::scalar Foam::pfcBodyStretch::rigidGap(const vector& d, word& where) const
{
    return smallestGap(d, true, where);
}


Foam::scalar Foam::pfcBodyStretch::smallestGap
(
    const vector& d,
    const bool rigidBox,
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
        for (const bool low : {true, false})
        {
            // The body's gap on this side; the rigid box's edge is that
            // side's margin (squeezed or not) closer to the wall.
            const scalar bodyGap =
                low
              ? body_.min()[i] + d[i] - domain_.min()[i]
              : domain_.max()[i] - body_.max()[i] - d[i];
            const scalar g = rigidBox ? bodyGap - sideMargin(bodyGap) : bodyGap;
            if (g < smallest)
            {
                smallest = g;
                where = word(axisName[i]) + (low ? " min" : " max");
            }
        }
    }
    return smallest;
}


Foam::vector Foam::pfcBodyStretch::limitToGap
(
    const vector& d,
    const scalar minGap,
    word& where
) const
{
    // The smallest body gap G on a side at which the rigid box's gap there,
    // G - sideMargin(G) (increasing in G), is still minGap.
    scalar smallestBodyGap = rigidMargin_ + minGap;
    if (marginSqueezeGap_ > 0 && minGap < marginSqueezeGap_)
    {
        smallestBodyGap =
            minGap*(rigidMargin_ + marginSqueezeGap_)/marginSqueezeGap_;
    }
    smallestBodyGap = max(smallestBodyGap, minGap);

    vector limited = d;
    where = "none";
    for (direction i = 0; i < 3; ++i)
    {
        if (!movable(i))
        {
            continue;
        }
        const scalar lowest =
            min(smallestBodyGap - (body_.min()[i] - domain_.min()[i]), 0);
        const scalar highest =
            max((domain_.max()[i] - body_.max()[i]) - smallestBodyGap, 0);
        if (limited[i] < lowest)
        {
            limited[i] = lowest;
            where = word(axisName[i]) + " min";
        }
        else if (limited[i] > highest)
        {
            limited[i] = highest;
            where = word(axisName[i]) + " max";
        }
    }
    return limited;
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
        // Distances from the low wall (and, mirrored, from the high wall) of
        // the reference rigid-box edge and body edge, and where they go.
        const scalar lo = domain_.min()[i];
        const scalar hi = domain_.max()[i];
        const scalar bodyLow = body_.min()[i] - lo;
        const scalar bodyHigh = hi - body_.max()[i];
        const scalar edgeLow = bodyLow - rigidMargin_;
        const scalar edgeHigh = bodyHigh - rigidMargin_;
        const scalar bodyLow1 = bodyLow + d;
        const scalar bodyHigh1 = bodyHigh - d;
        const scalar edgeLow1 = bodyLow1 - sideMargin(bodyLow1);
        const scalar edgeHigh1 = bodyHigh1 - sideMargin(bodyHigh1);
        const scalar middle = 0.5*(body_.min()[i] + body_.max()[i]);
        forAll(points, pointi)
        {
            const scalar X = points0_[pointi][i];
            points[pointi][i] =
                X <= middle
              ? lo + squeezeSide(X - lo, edgeLow, bodyLow, edgeLow1, bodyLow1)
              : hi - squeezeSide(hi - X, edgeHigh, bodyHigh, edgeHigh1, bodyHigh1);
        }
    }
    return tpoints;
}
