// Particle-fluid forces besides the drag law (fluid_adapter/models/src/particle_fluid.cpp,
// drag_law.cpp): pressure-gradient force (paper eq. 7), the beta <-> Ksl
// conversion (eq. 8), and the Ergun packed bed of cases/ergun_bed/README.md.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "pfc/core/user_error.hpp"
#include "pfc/models/drag_law.hpp"
#include "pfc/models/particle_fluid.hpp"

namespace {

using pfc::UserError;
using pfc::models::beta_from_ksl;
using pfc::models::drag_force;
using pfc::models::ksl_from_beta;
using pfc::models::make_drag_law;
using pfc::models::particle_volume;
using pfc::models::pressure_gradient_force;
using pfc::models::pressure_gradient_force_kinematic;
using pfc::models::slip_speed;
using pfc::models::Vec3;
using ::testing::HasSubstr;

constexpr double kRel = 2e-6;

TEST(ParticleFluidPressureGradient, HydrostaticPressureGivesArchimedesBuoyancy) {
  // Water at rest, g = (0, 0, -9.81): grad p = rho g = (0, 0, -9810) Pa/m.
  // d = 1 mm: V_p = pi/6 1e-9 = 5.235988e-10 m3,
  //   F_p = -V_p grad p = (0, 0, 5.235988e-10 * 9810) = (0, 0, 5.136504e-6) N, upwards, = rho_f V_p g.
  const Vec3 f = pressure_gradient_force(1e-3, {0.0, 0.0, -9810.0});
  EXPECT_EQ(f[0], 0.0);
  EXPECT_EQ(f[1], 0.0);
  EXPECT_NEAR(f[2], 5.136504e-6, kRel * 5.136504e-6);
}

TEST(ParticleFluidPressureGradient, KinematicPressureIsMultipliedByTheDensity) {
  // OpenFOAM incompressible p is p/rho [m2/s2]: the same water column has
  // grad(p/rho) = (0, 0, -9.81) m/s2; without rho_f the force would be 1000 times too small.
  const Vec3 dynamic = pressure_gradient_force(1e-3, {120.0, -30.0, -9810.0});
  const Vec3 kinematic = pressure_gradient_force_kinematic(1e-3, 1000.0, {0.12, -0.03, -9.81});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(kinematic[i], dynamic[i], 1e-12 * std::fabs(dynamic[i]));
  // A pressure drop along x pushes the particle down the gradient: grad p = (-1000, 0, 0) Pa/m
  //   F_p = (5.235988e-7, 0, 0) N
  EXPECT_NEAR(pressure_gradient_force(1e-3, {-1000.0, 0.0, 0.0})[0], 5.235988e-7, kRel * 5.235988e-7);
}

TEST(ParticleFluidDragForce, VectorFromKslAndVelocities) {
  // u - v = (1, 2, 3) - (0, 0, 1) = (1, 2, 2), |u - v| = 3; F = Ksl (u - v) = 2 (1, 2, 2)
  const Vec3 u{1.0, 2.0, 3.0}, v{0.0, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(slip_speed(u, v), 3.0);
  const Vec3 f = drag_force(2.0, u, v);
  EXPECT_DOUBLE_EQ(f[0], 2.0);
  EXPECT_DOUBLE_EQ(f[1], 4.0);
  EXPECT_DOUBLE_EQ(f[2], 4.0);
}

TEST(ParticleFluidBeta, ConversionOfPaperEquation8) {
  // beta = Ksl (1 - eps) / V_p. Ksl = 6.152286e-5 N s/m, eps = 0.6, d = 1 mm:
  //   beta = 6.152286e-5 * 0.4 / 5.235988e-10 = 47000.0 kg/(m3 s)
  EXPECT_NEAR(beta_from_ksl(6.152286e-5, 0.6, 1e-3), 47000.0, kRel * 47000.0);
  EXPECT_NEAR(ksl_from_beta(47000.0, 0.6, 1e-3), 6.152286e-5, kRel * 6.152286e-5);
  for (double eps : {0.4, 0.7, 0.99})
    EXPECT_NEAR(ksl_from_beta(beta_from_ksl(3e-5, eps, 2e-3), eps, 2e-3), 3e-5, 1e-15);
  EXPECT_EQ(beta_from_ksl(3e-5, 1.0, 1e-3), 0.0);
  try {
    ksl_from_beta(10.0, 1.0, 1e-3);
    ADD_FAILURE() << "no pfc::UserError";
  } catch (const UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr("eps = 1 must be < 1"));
  }
}

TEST(ParticleFluidErgunBed, PressureDropOfTheValidationNotes) {
  // cases/ergun_bed/README.md, CFDEMcoupling's ErgunTest: d = 1 mm, gas rho = 10, mu = 1.5e-3,
  // eps = 0.4513, L = 0.0156 m; dP = 23.0, 115.1, 230.5 Pa at U = 0.002, 0.01, 0.02 m/s.
  // Fixed bed, model A: 0 = -eps grad p - n Ksl u, n = (1 - eps) / V_p, u = U / eps:
  //   dP = L (1 - eps) Ksl U / (V_p eps^2) = L beta U / eps^2.
  // By hand at U = 0.002: 150 * 1.5e-3 * 0.002 * 0.5487^2 / (0.4513^3 * 1e-6) = 1473.9 Pa/m,
  //   1.75 * 10 * 0.002^2 * 0.5487 / (0.4513^3 * 1e-3) = 0.418 Pa/m; (1473.9 + 0.4) * 0.0156 = 23.0 Pa.
  const auto law = make_drag_law("ergun_wen_yu");
  const double eps = 0.4513, length = 0.0156, d = 1e-3;
  const struct { double u_superficial, dp; } points[] = {{0.002, 23.0}, {0.01, 115.1}, {0.02, 230.5}};
  for (const auto& p : points) {
    const double ksl = law->ksl({eps, d, 10.0, 1.5e-3, p.u_superficial / eps});
    const double dp = length * (1 - eps) * ksl * p.u_superficial / (particle_volume(d) * eps * eps);
    EXPECT_NEAR(dp, p.dp, 0.1) << "U " << p.u_superficial;
  }
}

}  // namespace
