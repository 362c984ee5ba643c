#pragma once
// The large rigid body of a pfcFluidFoam case: one wall patch of the mesh
// (constant/couplingProperties, dictionary `body`), moved with the pose that
// the body participant sends (body_kinematics) and pushed by the fluid
// (body_traction). See docs/fluid-adapter.md and docs/moving-body-mesh.md.
//
// Timing (serial staggered, order [body, fluid]): the pose received in window
// k is the body's at the window's end; the mesh moves linearly from the pose
// of the previous window's end to it over the fluid's substeps, and the
// traction sent is the one at the window's end.
//
// Units: SI. p is kinematic (p/rho_f); the traction is in N and N m.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fvCFD.H"

namespace Foam {
class dynamicFvMesh;
class pfcBodyStretch;
namespace functionObjects {
class forces;
}
}  // namespace Foam

namespace pfc::fluid {

// What the body did in a window, for the monitors.
struct BodyReport {
  bool present = false;
  Foam::vector centre = Foam::Zero;  // [m] centre of the body in the mesh (the pose the mesh holds)
  double gap = 0;                    // [m] smallest body-box to domain-face distance along moving directions
  bool frozen = false;               // the mesh held the body short of a wall in this window (freezeGap)
  Foam::vector force = Foam::Zero;   // [N] whole body (mirror images summed)
  Foam::vector torque = Foam::Zero;  // [N m] about the centre
};

class BodyCoupling {
 public:
  // Reads and checks the `body` dictionary of couplingProperties against the
  // mesh and constant/dynamicMeshDict. Every inconsistency is a UserError
  // naming the file, the key and what to change.
  BodyCoupling(Foam::dynamicFvMesh& mesh, const Foam::IOdictionary& couplingProperties, double rho_f);
  ~BodyCoupling();

  bool present() const { return present_; }
  // The mesh follows the body (not fixed, and the mesh uses pfcBodyStretch).
  bool moving() const { return moving_; }
  const Foam::word& patch_name() const { return patch_name_; }
  Foam::label patch_id() const { return patch_id_; }

  // Checks that U is fixedValue on the body patch (its value is set here).
  void check_velocity_condition(const Foam::volVectorField& U) const;

  // A new window starts from the pose the last one ended with (no motion
  // when no kinematics arrive for it).
  void begin_window();

  // The pose at the end of window `window` [13 values, pfc/protocol/fields.hpp
  // BodyKinematics]; a non-finite value is a UserError naming the field and
  // sync point.
  void set_target(const double* kinematics, std::size_t count, std::uint64_t window);

  // Substep s (0-based) of n: moves the mesh to the pose interpolated between
  // the previous and the target pose (mesh.update()), held along a wall's
  // normal where the gap would fall below freezeGap (pfcBodyStretch::
  // limitToGap), then sets U on the body patch to the mesh's
  // translation velocity plus w x (x_face - x_centre).
  void move(int s, int n, double dt, Foam::volVectorField& U);

  // Force and torque of the whole body at the current state; a non-finite
  // value is a UserError naming the field and sync point.
  void compute_traction(std::uint64_t window, double time);

  // The six values of body_traction (Fx Fy Fz Tx Ty Tz).
  std::vector<double> traction_row() const;
  const BodyReport& report() const { return report_; }

 private:
  Foam::vector mirrored_force(const Foam::vector& f) const;
  Foam::boundBox whole_body_box(const Foam::boundBox& box) const;
  // body { wallMesh "<STL>"; wallMeshTolerance <m>; }: the DEM's wall mesh has
  // the patch's bounding box (mirror images included), else a UserError naming
  // both files, the boxes and the fix.
  void check_wall_mesh(const Foam::dictionary& body, const std::string& key, const Foam::boundBox& patchBox) const;
  Foam::vector mirrored_torque(const Foam::vector& t) const;

  Foam::dynamicFvMesh& mesh_;
  std::string file_;  // couplingProperties, for messages
  bool present_ = false;
  bool fixed_ = false;
  bool moving_ = false;
  Foam::word patch_name_;
  Foam::label patch_id_ = -1;
  Foam::vector centre0_ = Foam::Zero;  // [m] centre at t = 0 (couplingProperties)
  double freeze_gap_ = 0;              // [m]
  double rho_f_ = 0;
  Foam::pfcBodyStretch* stretch_ = nullptr;
  // Mirror planes: unit normal and a point of each symmetry plane.
  std::vector<Foam::vector> mirror_normals_;
  std::vector<Foam::word> mirror_names_;
  // Displacement and angular velocity at the start and the end of this window.
  Foam::vector d_start_ = Foam::Zero, d_end_ = Foam::Zero;
  Foam::vector w_start_ = Foam::Zero, w_end_ = Foam::Zero;
  Foam::vector d_applied_ = Foam::Zero;  // what the mesh holds now
  bool was_frozen_ = false;
  std::unique_ptr<Foam::functionObjects::forces> forces_;
  BodyReport report_;
};

}  // namespace pfc::fluid
