#pragma once
// Mass, volume and inertia of the body's solid, about its centre of mass.
// The body frame used by the integrator is the principal frame (a diagonal
// inertia); `to_principal` rotates the shape's own frame (the frame its
// geometry is given in: the cylinder's axis along z, the box's edges along
// x y z, an STL file's axes) into it, so that orientations given by the user
// and sent to the fluid stay those of the shape's own frame.
#include <string>

#include "pfc/rigidbody/rigid_state.hpp"

namespace pfc::rigidbody {

struct MassProperties {
  double volume = 0;                              // [m3]
  double mass = 0;                                // [kg]
  Vector3d principal_inertia = Vector3d::Ones();  // I1 I2 I3 about the principal axes [kg m2]
  // Rotation from the principal frame to the shape's own frame (identity for
  // sphere, cylinder and box): shape_q = principal_q * to_principal.inverse().
  Quaterniond to_principal = Quaterniond::Identity();
  // The centre of mass in the shape's own coordinates [m] (zero for the
  // analytic shapes; for an STL where in the file's coordinates it lies).
  Vector3d centre_in_shape = Vector3d::Zero();

  // Inertia tensor in the shape's own frame, about the centre of mass.
  Matrix3d inertia_in_shape() const;
};

// Homogeneous solids; `density` [kg/m3].
MassProperties sphere_mass(double radius, double density);
MassProperties cylinder_mass(double radius, double length, double density);  // axis along z
MassProperties box_mass(const Vector3d& size, double density);               // edges along x y z

// The principal axes and moments of an inertia tensor `inertia` (about the
// centre of mass, shape frame) of a solid of `volume` and `mass`. Throws
// pfc::UserError naming `what` when the tensor is not positive definite or
// its moments break the triangle inequality (no solid has such an inertia).
MassProperties from_inertia_tensor(const Matrix3d& inertia, double volume, double mass, const Vector3d& centre,
                                   const std::string& what);

// Scales the properties to a given total mass (the input gave mass, not density).
MassProperties with_mass(MassProperties m, double mass);

}  // namespace pfc::rigidbody
