#include "bodyCoupling.H"

#include <fmt/format.h>

#include <cmath>
#include <tuple>

#include "dynamicFvMesh.H"
#include "dynamicMotionSolverFvMesh.H"
#include "forces.H"
#include "staticFvMesh.H"
#include "triSurface.H"
#include "pfcBodyStretch.H"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::fluid {
namespace {
using protocol::fields::BodyKinematics;
using protocol::fields::BodyTraction;

std::string str(const Foam::vector& v) { return fmt::format("({:.9g} {:.9g} {:.9g})", v.x(), v.y(), v.z()); }

std::string patch_list(const Foam::polyBoundaryMesh& patches) {
  std::string all;
  for (const auto& name : patches.names()) all += (all.empty() ? "" : " ") + std::string(name);
  return "(" + all + ")";
}

bool finite(const Foam::vector& v) { return std::isfinite(v.x()) && std::isfinite(v.y()) && std::isfinite(v.z()); }

// Reflection of a vector through the plane of unit normal n (through the origin).
Foam::vector reflect(const Foam::vector& v, const Foam::vector& n) { return v - 2 * (v & n) * n; }
}  // namespace

BodyCoupling::BodyCoupling(Foam::dynamicFvMesh& mesh, const Foam::IOdictionary& couplingProperties, double rho_f)
    : mesh_(mesh), file_(couplingProperties.objectPath()), rho_f_(rho_f) {
  stretch_ = Foam::pfcBodyStretch::of(mesh);
  const std::string dynamicMeshDict = mesh.time().constant() + "/dynamicMeshDict";
  const Foam::dictionary* body = couplingProperties.findDict("body");
  if (!body) {
    if (stretch_)
      throw UserError(fmt::format("{} selects the motion solver pfcBodyStretch, but {} has no body dictionary; add "
                                  "body {{ patch <the body's patch>; centre (x y z); }} to {}, or remove {}",
                                  dynamicMeshDict, file_, file_, dynamicMeshDict));
    return;
  }
  present_ = true;
  const std::string key = file_ + ": body";

  // The patch.
  if (!body->found("patch"))
    throw UserError(fmt::format("{}: no key patch; name the body's wall patch, e.g. patch body;", key));
  patch_name_ = body->get<Foam::word>("patch");
  const auto& patches = mesh.boundaryMesh();
  patch_id_ = patches.findPatchID(patch_name_);
  if (patch_id_ < 0)
    throw UserError(fmt::format("{} {{ patch {}; }}: the mesh has no patch '{}'; its patches are {} "
                                "(constant/polyMesh/boundary)",
                                key, patch_name_.c_str(), patch_name_.c_str(), patch_list(patches)));
  if (!body->found("centre"))
    throw UserError(fmt::format("{}: no key centre; give the body's centre of mass at t = 0, e.g. centre (0 0 0.1);",
                                key));
  centre0_ = body->get<Foam::vector>("centre");
  fixed_ = body->getOrDefault<bool>("fixed", false);
  freeze_gap_ = body->getOrDefault<Foam::scalar>("freezeGap", 0.0);
  if (!(freeze_gap_ >= 0))
    throw UserError(fmt::format("{}: freezeGap {} must be >= 0 [m]", key, freeze_gap_));

  // The mesh motion.
  if (!fixed_ && !stretch_) {
    const std::string selected = Foam::isA<Foam::dynamicMotionSolverFvMesh>(mesh)
                                     ? " selects another motion solver"
                                     : (Foam::isA<Foam::staticFvMesh>(mesh) ? " is absent" : " selects another mesh");
    throw UserError(fmt::format(
        "{} describes a moving body, but {}{}: add {} with\n  dynamicFvMesh dynamicMotionSolverFvMesh;\n  "
        "motionSolver pfcBodyStretch;\nor set fixed true; in the body dictionary for a body at rest",
        key, dynamicMeshDict, selected, dynamicMeshDict));
  }
  moving_ = !fixed_;

  // The body lies in the mesh at start: its centre in the mesh's bounding box,
  // and its patch around the centre (the centroid of the patch's faces,
  // completed by its mirror images, within half the body's size of it).
  const Foam::boundBox meshBox(mesh.points(), true);
  const double tol = 1e-9 * meshBox.mag();
  Foam::boundBox grown(meshBox);
  grown.inflate(1e-9);
  if (!grown.contains(centre0_))
    throw UserError(fmt::format("{} {{ centre {}; }} lies outside the mesh, whose bounding box is {} to {}; the "
                                "body must start inside the fluid mesh",
                                key, str(centre0_), str(meshBox.min()), str(meshBox.max())));

  // Mirror planes: symmetry patches through the centre.
  const Foam::wordList mirrors = body->getOrDefault<Foam::wordList>("mirrorPlanes", Foam::wordList());
  for (const Foam::word& name : mirrors) {
    const Foam::label id = patches.findPatchID(name);
    if (id < 0)
      throw UserError(fmt::format("{} {{ mirrorPlanes (... {} ...); }}: the mesh has no patch '{}'; its patches are {}",
                                  key, name.c_str(), name.c_str(), patch_list(patches)));
    const Foam::polyPatch& pp = patches[id];
    if (pp.type() != "symmetryPlane" && pp.type() != "symmetry")
      throw UserError(fmt::format("{} {{ mirrorPlanes (... {} ...); }}: patch '{}' is of type {}; a mirror plane "
                                  "must be a symmetryPlane (or symmetry) patch",
                                  key, name.c_str(), name.c_str(), pp.type().c_str()));
    Foam::vector sum = Foam::gSum(pp.faceAreas());
    const double area = Foam::gSum(Foam::mag(pp.faceAreas()));
    if (!(area > 0) || Foam::mag(sum) < (1 - 1e-6) * area)
      throw UserError(fmt::format("{} {{ mirrorPlanes (... {} ...); }}: patch '{}' is not one plane; a mirror plane "
                                  "must be flat",
                                  key, name.c_str(), name.c_str()));
    const Foam::vector n = sum / Foam::mag(sum);
    const Foam::point p0 = Foam::gSum(Foam::mag(pp.faceAreas()) * pp.faceCentres()) / area;
    if (std::abs((centre0_ - p0) & n) > 1e-6 * meshBox.mag())
      throw UserError(fmt::format("{} {{ mirrorPlanes (... {} ...); }}: the body's centre {} lies {:.6g} m off the "
                                  "plane of patch '{}'; a mirror plane must pass through the body's centre",
                                  key, name.c_str(), str(centre0_), std::abs((centre0_ - p0) & n), name.c_str()));
    mirror_normals_.push_back(n);
    mirror_names_.push_back(name);
  }

  const Foam::polyPatch& bp = patches[patch_id_];
  const double bodyArea = Foam::gSum(Foam::mag(bp.faceAreas()));
  if (!(bodyArea > 0))
    throw UserError(fmt::format("{} {{ patch {}; }}: the patch has no faces", key, patch_name_.c_str()));
  Foam::point centroid = Foam::gSum(Foam::mag(bp.faceAreas()) * bp.faceCentres()) / bodyArea;
  for (const Foam::vector& n : mirror_normals_) centroid -= n * ((centroid - centre0_) & n);
  const Foam::boundBox bodyBox(Foam::pointField(mesh.points(), bp.meshPoints()), true);
  const double size = Foam::cmptMax(bodyBox.span());
  if (Foam::mag(centroid - centre0_) > 0.5 * size + tol)
    throw UserError(fmt::format("{} {{ patch {}; centre {}; }}: the patch lies around {} (its faces' centroid, mirror "
                                "images included), {:.6g} m from the centre, more than half its size ({:.6g} m); "
                                "the centre must be the body's centre at t = 0",
                                key, patch_name_.c_str(), str(centre0_), str(centroid),
                                Foam::mag(centroid - centre0_), size));

  if (body->found("wallMesh")) check_wall_mesh(*body, key, bodyBox);

  if (stretch_) {
    stretch_->attach(patch_id_);
    Foam::word where;
    const double g = stretch_->gap(Foam::Zero, where);
    if (g <= tol)
      throw UserError(fmt::format("{} {{ patch {}; }}: the body's box touches the domain's {} face at start (gap "
                                  "{:.6g} m); the body must start inside the fluid, away from the walls",
                                  key, patch_name_.c_str(), where.c_str(), g));
    report_.gap = g;
  }

  // The fluid's force on the patch: OpenFOAM's forces (pressure and viscous
  // stress, p kinematic times rhoInf), moments about the origin (shifted to
  // the centre in compute_traction, which moves with the body).
  Foam::dictionary dict;
  dict.add("type", Foam::functionObjects::forces::typeName);
  dict.add("patches", Foam::wordList{patch_name_});
  dict.add("p", "p");
  dict.add("U", "U");
  dict.add("rho", "rhoInf");
  dict.add("rhoInf", rho_f_);
  dict.add("CofR", Foam::vector::zero);
  dict.add("log", false);
  forces_ = std::make_unique<Foam::functionObjects::forces>("pfcBodyTraction", mesh_, dict);
  report_.present = true;
  report_.centre = centre0_;
}

BodyCoupling::~BodyCoupling() = default;

// The box of `box` and of its images in the mirror planes (through the centre):
// the whole body's, when the mesh holds a half or a quarter of it.
Foam::boundBox BodyCoupling::whole_body_box(const Foam::boundBox& box) const {
  Foam::pointField corners(box.points());
  for (const Foam::vector& n : mirror_normals_) {
    const Foam::label m = corners.size();
    corners.setSize(2 * m);
    for (Foam::label i = 0; i < m; ++i) corners[m + i] = corners[i] - 2 * ((corners[i] - centre0_) & n) * n;
  }
  return Foam::boundBox(corners, false);
}

// The DEM's wall mesh of this body (its STL, docs/fluid-adapter.md) must be the body the
// fluid's patch describes, at the same place and of the same size at t = 0: a
// file in millimetres, another body's or a shifted one would give the particles
// a wall where the fluid has none. Compared as bounding boxes, both completed by
// the mirror images (a quarter patch against a whole or a quarter STL).
void BodyCoupling::check_wall_mesh(const Foam::dictionary& body, const std::string& key,
                                   const Foam::boundBox& patchBox) const {
  const Foam::fileName given = body.get<Foam::fileName>("wallMesh");
  const Foam::fileName path = given.isAbsolute() ? given : mesh_.time().path() / given;
  const std::string boundary = mesh_.time().constant() + "/polyMesh/boundary";
  if (!Foam::isFile(path))
    throw UserError(fmt::format("{} {{ wallMesh \"{}\"; }}: no file {} (the path is relative to the fluid case "
                                "folder {}); name the STL of the DEM's wall mesh of this body",
                                key, given.c_str(), path.c_str(), mesh_.time().path().c_str()));
  const Foam::triSurface surface(path);
  if (surface.points().empty())
    throw UserError(fmt::format("{} {{ wallMesh \"{}\"; }}: {} holds no triangles", key, given.c_str(),
                                path.c_str()));
  const Foam::boundBox fluid = whole_body_box(patchBox);
  const Foam::boundBox dem = whole_body_box(Foam::boundBox(surface.points(), false));
  const double size = Foam::cmptMax(fluid.span());
  const double tolerance = body.getOrDefault<Foam::scalar>("wallMeshTolerance", 0.01 * size);
  if (!(tolerance >= 0))
    throw UserError(fmt::format("{}: wallMeshTolerance {} must be >= 0 [m]", key, tolerance));
  static const char* const axes[3] = {"x", "y", "z"};
  double worst = 0;
  std::string where;
  for (Foam::direction i = 0; i < 3; ++i)
    for (const auto& [a, b, side] : {std::tuple{fluid.min()[i], dem.min()[i], "min"},
                                     std::tuple{fluid.max()[i], dem.max()[i], "max"}})
      if (std::abs(a - b) > worst) {
        worst = std::abs(a - b);
        where = fmt::format("{} {}", axes[i], side);
      }
  if (worst > tolerance)
    throw UserError(fmt::format(
        "{} {{ wallMesh \"{}\"; }}: the DEM's wall mesh {} spans {} to {}, the fluid's body patch '{}' ({}{}) "
        "spans {} to {}: they differ by {:.6g} m at {}, more than wallMeshTolerance {:.6g} m{}. Both must be the "
        "same body at t = 0, in metres: give the STL the DEM script reads (fix mesh/surface ... file), or correct "
        "it (its units, its position), or the fluid's mesh; raise wallMeshTolerance only for a known, small "
        "difference",
        key, given.c_str(), path.c_str(), str(dem.min()), str(dem.max()), patch_name_.c_str(), boundary,
        mirror_names_.empty() ? "" : ", mirror images included", str(fluid.min()), str(fluid.max()), worst, where,
        tolerance, body.found("wallMeshTolerance") ? "" : " (the default, 1% of the body's size)"));
  Foam::Info << "pfcFluidFoam: the DEM's wall mesh " << path << " matches the body patch " << patch_name_
             << " within " << worst << " m (wallMeshTolerance " << tolerance << " m)" << Foam::endl;
}

void BodyCoupling::check_velocity_condition(const Foam::volVectorField& U) const {
  if (!present_) return;
  const auto& Ub = U.boundaryField()[patch_id_];
  if (Ub.type() != "fixedValue")
    throw UserError(fmt::format("{}/U: the body patch '{}' has type {}; it must be fixedValue (pfcFluidFoam sets "
                                "its value each step to the body's velocity)",
                                mesh_.time().timeName().c_str(), patch_name_.c_str(), Ub.type().c_str()));
}

void BodyCoupling::begin_window() {
  d_start_ = d_end_;
  w_start_ = w_end_;
  report_.frozen = false;
}

void BodyCoupling::set_target(const double* k, std::size_t count, std::uint64_t window) {
  if (count != BodyKinematics::width)
    throw UserError(fmt::format("{} of window {} has {} values; expected {} (see protocols/fields.md)",
                                BodyKinematics::name, window, count, static_cast<std::size_t>(BodyKinematics::width)));
  for (std::size_t c = 0; c < count; ++c)
    if (!std::isfinite(k[c]))
      throw UserError(fmt::format("participant 'fluid' received a non-finite value in field {} at sync point {}: "
                                  "column {} ({}) is {}",
                                  BodyKinematics::name, window, c, BodyKinematics::columns[c], k[c]));
  if (!moving_) return;
  const Foam::vector x(k[BodyKinematics::x], k[BodyKinematics::y], k[BodyKinematics::z]);
  d_end_ = x - centre0_;
  w_end_ = Foam::vector(k[BodyKinematics::wx], k[BodyKinematics::wy], k[BodyKinematics::wz]);
  const double tol = 1e-9 * stretch_->referenceDomain().mag();
  static const char* const axes[3] = {"x", "y", "z"};
  for (Foam::direction i = 0; i < 3; ++i)
    if (!stretch_->movable(i) && std::abs(d_end_[i]) > tol)
      throw UserError(fmt::format("{} at sync point {} moves the body to {}, {:.6g} m along {} from its centre at "
                                  "t = 0; but the patch '{}' reaches a face of the domain in {} (a symmetry plane "
                                  "through the body), so the mesh cannot follow: constrain the body to move "
                                  "within that plane",
                                  BodyKinematics::name, window, str(x), d_end_[i], axes[i], patch_name_.c_str(),
                                  axes[i]));
}

void BodyCoupling::move(int s, int n, double dt, Foam::volVectorField& U) {
  if (!present_) return;
  const double f = static_cast<double>(s + 1) / n;
  Foam::vector translation = Foam::Zero;
  if (moving_) {
    const Foam::vector target = d_start_ + f * (d_end_ - d_start_);
    // Short of a wall the mesh holds the body at the smallest gap it can
    // take (its rigid box, squeezed or not, and the body both freezeGap from
    // the wall) along that wall's normal only: it still follows the body
    // along the wall. A zero freezeGap still keeps the cells valid.
    const double min_gap = freeze_gap_ > 0 ? freeze_gap_ : 1e-9 * stretch_->referenceDomain().mag();
    Foam::word where;
    const Foam::vector allowed = stretch_->limitToGap(target, min_gap, where);
    const bool freeze = where != "none";
    if (freeze != was_frozen_) {
      if (freeze)
        Foam::Info << "pfcFluidFoam: the body comes within freezeGap " << freeze_gap_ << " m of the domain's "
                   << where << " face (the body, or the box that moves rigidly with it, rigidMargin): the mesh "
                   << "holds it there along that face's normal and follows it along the face" << Foam::endl;
      else
        Foam::Info << "pfcFluidFoam: the body is back above freezeGap: the mesh follows it again" << Foam::endl;
      was_frozen_ = freeze;
    }
    report_.frozen = report_.frozen || freeze;
    const Foam::vector previous = d_applied_;
    d_applied_ = allowed;
    stretch_->setDisplacement(d_applied_);
    mesh_.update();
    translation = (d_applied_ - previous) / dt;
    report_.gap = stretch_->gap(d_applied_, where);
  }
  report_.centre = centre0_ + d_applied_;
  // Rotation: only the wall velocity spins (the mesh does not rotate).
  const Foam::vector w = w_start_ + f * (w_end_ - w_start_);
  const Foam::vectorField& Cf = mesh_.Cf().boundaryField()[patch_id_];
  U.boundaryFieldRef()[patch_id_] == (translation + (w ^ (Cf - report_.centre)));
}

void BodyCoupling::compute_traction(std::uint64_t window, double time) {
  if (!present_) return;
  forces_->calcForcesMoment();
  const Foam::vector f = forces_->forceEff();
  // Moment about the origin, shifted to the body's centre: sum (r - c) x f.
  const Foam::vector t = forces_->momentEff() - (report_.centre ^ f);
  report_.force = mirrored_force(f);
  report_.torque = mirrored_torque(t);
  if (!finite(report_.force) || !finite(report_.torque))
    throw UserError(fmt::format("participant 'fluid' computed a non-finite value in field {} at sync point {} "
                                "(t = {:.6g} s): force {}, torque {} on patch '{}'",
                                BodyTraction::name, window, time, str(report_.force), str(report_.torque),
                                patch_name_.c_str()));
}

// The images of the body in the mirror planes: every combination of the k
// reflections (2^k images). A force is a vector; a torque about a centre on
// the planes is a pseudovector (it changes sign under each reflection).
Foam::vector BodyCoupling::mirrored_force(const Foam::vector& f) const {
  std::vector<Foam::vector> images{f};
  for (const Foam::vector& n : mirror_normals_) {
    const std::size_t m = images.size();
    for (std::size_t i = 0; i < m; ++i) images.push_back(reflect(images[i], n));
  }
  Foam::vector sum = Foam::Zero;
  for (const auto& v : images) sum += v;
  return sum;
}

Foam::vector BodyCoupling::mirrored_torque(const Foam::vector& t) const {
  std::vector<Foam::vector> images{t};
  for (const Foam::vector& n : mirror_normals_) {
    const std::size_t m = images.size();
    for (std::size_t i = 0; i < m; ++i) images.push_back(-reflect(images[i], n));
  }
  Foam::vector sum = Foam::Zero;
  for (const auto& v : images) sum += v;
  return sum;
}

std::vector<double> BodyCoupling::traction_row() const {
  std::vector<double> row(BodyTraction::width);
  for (int d = 0; d < 3; ++d) {
    row[BodyTraction::Fx + d] = report_.force[d];
    row[BodyTraction::Tx + d] = report_.torque[d];
  }
  return row;
}

}  // namespace pfc::fluid
