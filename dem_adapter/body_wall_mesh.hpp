#pragma once
// The body as a wall mesh of the user's LIGGGHTS script: the `fix NAME all
// mesh/surface/stress file X.stl ... reference_point X Y Z` that --body-mesh
// names. This class is the LIGGGHTS side of it: it finds the fix, reads its
// nodes, its reference point (f_NAME[7..9], moved with the mesh) and the
// particles' force and torque on it (f_NAME[1..6], torque about the reference
// point), and moves it rigidly.
//
// Moving (only when the participant needs body_kinematics): pfc-liggghts adds
//   fix pfc_body_rates all property/global pfc_body_rates vector 0 0 0 0 0 0
//   variable pfc_body_vx equal f_pfc_body_rates[1]   ... (six of them)
//   fix pfc_body_move_v all move/mesh mesh NAME linear/variable v_pfc_body_vx v_pfc_body_vy v_pfc_body_vz
//   fix pfc_body_move_x all move/mesh mesh NAME rotate/variable origin c axis 1 0 0 omega v_pfc_body_wx
//   (and _y, _z).
// Averaging (when the participant offers contact_forces and every window starts
// at a multiple of its DEM steps N): it adds
//   fix pfc_body_force all ave/time 1 N N f_NAME[1] ... f_NAME[6]
// whose value after a window's steps is the mean over exactly those N steps.
// Either is set up by one `run 0` (setup()).
// The rates are written into the property/global's values from C++ each
// window: the variables are never redefined (redefinition shifts the indices
// that the movers cached at setup, which `run N pre no` does not redo), and its
// global_freq is 1 (a variable reading it divides the step by it).
#include <array>
#include <string>
#include <vector>

#include "closed_surface.hpp"
#include "liggghts_session.hpp"
#include "particle_ledger.hpp"
#include "rigid_motion.hpp"

namespace pfc::dem {

class BodyWallMesh {
 public:
  struct Context {
    std::string participant;  // for messages
    std::string script;       // the LIGGGHTS script
    std::string fix;          // the mesh fix's ID (--body-mesh)
    std::string where;        // script:line of the fix command
    std::string stl;          // its STL file, as the script names it
  };
  // Finds the fix (a UserError if the script no longer has it after running,
  // or if it is not a surface mesh), reads its nodes, and checks that every
  // node lies inside the simulation box.
  BodyWallMesh(Liggghts& lmp, Context context);
  // The movers above; then setup().
  void install_movers();
  // The fix ave/time above over `steps` DEM steps; then setup().
  void average_force_over(int steps);
  void setup();  // `run 0`: new fixes take part only after a setup (`run N pre no` skips them)
  long long step() const { return lmp_.step(); }

  const Context& context() const { return context_; }
  // The nodes of every triangle as the script placed the mesh, 3 per triangle.
  const std::vector<Vector3d>& start_nodes() const { return start_nodes_; }
  std::vector<Vector3d> nodes() const;  // now
  Vector3d reference_point() const;     // f_NAME[7..9] now
  // Force [N] and torque about the reference point [N m] of the particles on
  // the mesh at the last DEM step (f_NAME[1..6]).
  std::array<double, 6> force_and_torque() const;
  // Their mean over the last N steps ending at a multiple of N (average_force_over).
  std::array<double, 6> mean_force_and_torque() const;
  // The rates the movers apply from the next DEM step on (needs `moving`).
  void set_rates(const WindowRates& rates);
  // Largest extent of the mesh's bounding box as the script placed it [m].
  double size() const { return size_; }

  // Throws a UserError with the count and the first tag (and where it is)
  // when particles of `state` have their centres inside the mesh (at its pose
  // in the script). An open mesh has no inside: returns false without a check.
  bool check_no_particle_inside(const StateRows& state) const;

 private:
  void check_inside_box() const;
  void* fix_ = nullptr;      // LAMMPS_NS::FixMeshSurface*
  void* rates_ = nullptr;    // LAMMPS_NS::FixPropertyGlobal*
  void* average_ = nullptr;  // LAMMPS_NS::Fix* (ave/time)
  Liggghts& lmp_;
  Context context_;
  std::vector<Vector3d> start_nodes_;
  double size_ = 0;
};

}  // namespace pfc::dem
