#include "pfc/rigidbody/mass_properties.hpp"

#include <fmt/format.h>

#include <cmath>

#include "pfc/core/user_error.hpp"

namespace pfc::rigidbody {

namespace {
constexpr double kPi = 3.14159265358979323846;

MassProperties diagonal(double volume, double density, const Vector3d& moments) {
  MassProperties m;
  m.volume = volume;
  m.mass = volume * density;
  m.principal_inertia = moments;
  return m;
}
}  // namespace

Matrix3d MassProperties::inertia_in_shape() const {
  const Matrix3d r = to_principal.toRotationMatrix();
  return r * principal_inertia.asDiagonal() * r.transpose();
}

MassProperties sphere_mass(double radius, double density) {
  const double volume = 4.0 / 3.0 * kPi * radius * radius * radius;
  const double i = 0.4 * volume * density * radius * radius;
  return diagonal(volume, density, Vector3d(i, i, i));
}

MassProperties cylinder_mass(double radius, double length, double density) {
  const double volume = kPi * radius * radius * length;
  const double m = volume * density;
  const double side = m * (3 * radius * radius + length * length) / 12.0;
  return diagonal(volume, density, Vector3d(side, side, 0.5 * m * radius * radius));
}

MassProperties box_mass(const Vector3d& size, double density) {
  const double volume = size.prod();
  const double m = volume * density;
  const Vector3d s2 = size.cwiseProduct(size);
  return diagonal(volume, density, m / 12.0 * Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()));
}

MassProperties from_inertia_tensor(const Matrix3d& inertia, double volume, double mass, const Vector3d& centre,
                                   const std::string& what) {
  const Eigen::SelfAdjointEigenSolver<Matrix3d> eig(0.5 * (inertia + inertia.transpose()));
  const Vector3d l = eig.eigenvalues();  // ascending
  const double scale = l.cwiseAbs().maxCoeff();
  // A solid's principal moments are positive and each is at most the sum of
  // the other two; a round-off margin of 1e-9 of the largest.
  const double tol = 1e-9 * scale;
  if (!(l.minCoeff() > tol) || l(2) > l(0) + l(1) + tol)
    throw UserError(
        fmt::format("{}: the inertia tensor is not that of a solid (principal moments {:g} {:g} {:g} kg m2{}): give a "
                    "positive mass or density and a closed surface with outward (or all inward) normals",
                    what, l(0), l(1), l(2), l.minCoeff() > tol ? ", one larger than the sum of the other two" : ""));
  Matrix3d axes = eig.eigenvectors();
  if (axes.determinant() < 0) axes.col(2) = -axes.col(2);  // right-handed
  MassProperties m;
  m.volume = volume;
  m.mass = mass;
  m.principal_inertia = l;
  m.to_principal = Quaterniond(axes).normalized();
  m.centre_in_shape = centre;
  return m;
}

MassProperties with_mass(MassProperties m, double mass) {
  m.principal_inertia *= mass / m.mass;
  m.mass = mass;
  return m;
}

}  // namespace pfc::rigidbody
