// Single-particle settling (terminal_velocity, fluid_adapter/models/src/particle_fluid.cpp)
// against the analytic terminal velocities of cases/settling_sphere/README.md and over Re 0.1 - 1000 for every law.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "pfc/core/user_error.hpp"
#include "pfc/models/drag_law.hpp"
#include "pfc/models/particle_fluid.hpp"

namespace {

using pfc::UserError;
using pfc::models::drag_law_names;
using pfc::models::make_drag_law;
using pfc::models::particle_volume;
using pfc::models::SettlingInput;
using pfc::models::terminal_velocity;
using ::testing::HasSubstr;

// The CFDEMcoupling settling case: d = 100 um, rho_p = 3000, rho_f = 10, mu = 1e-4, g = 9.81.
const SettlingInput kCase{100e-6, 3000.0, 10.0, 1e-4, 9.81};

TEST(ParticleFluidSettling, TerminalVelocitiesOfTheValidationNotes) {
  const struct {
    const char* law;
    double velocity, reynolds;
  } expected[] = {{"stokes", 0.1630, 1.63}, {"schiller_naumann", 0.1373, 1.37}, {"di_felice", 0.1286, 1.29}};
  for (const auto& e : expected) {
    const auto r = terminal_velocity(*make_drag_law(e.law), kCase);
    EXPECT_NEAR(r.velocity, e.velocity, 0.005 * e.velocity) << e.law;
    EXPECT_NEAR(r.reynolds, e.reynolds, 0.005 * e.reynolds) << e.law;
  }
}

TEST(ParticleFluidSettling, StokesMatchesTheClosedForm) {
  // v = (rho_p - rho_f) g d^2 / (18 mu) = 2990 * 9.81 * 1e-8 / 1.8e-3 = 0.1629550 m/s
  const auto r = terminal_velocity(*make_drag_law("stokes"), kCase);
  EXPECT_NEAR(r.velocity, 0.1629550, 1e-10);
  EXPECT_GT(r.iterations, 0);
}

TEST(ParticleFluidSettling, ForceBalanceHoldsForEveryLaw) {
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    const auto r = terminal_velocity(*law, kCase);
    const double weight = (kCase.rho_p - kCase.rho_f) * particle_volume(kCase.d_p) * kCase.g;
    const double drag = law->ksl({1.0, kCase.d_p, kCase.rho_f, kCase.mu_f, r.velocity}) * r.velocity;
    EXPECT_NEAR(drag / weight, 1.0, 1e-9) << name;
  }
}

TEST(ParticleFluidSettling, SweepOverDiameterCoversRe0p1To1000ForEveryLaw) {
  // d from 30 um to 5 mm in the same fluid: Re from ~0.04 to ~3000 for every law.
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    double re_min = 1e300, re_max = 0, previous_v = 0;
    for (double d = 30e-6; d <= 5e-3; d *= 1.1) {
      SettlingInput in = kCase;
      in.d_p = d;
      const auto r = terminal_velocity(*law, in);
      ASSERT_TRUE(std::isfinite(r.velocity) && r.velocity > 0) << name << " d " << d;
      EXPECT_GT(r.velocity, previous_v) << name << ": a larger sphere settles faster, d " << d;
      const double weight = (in.rho_p - in.rho_f) * particle_volume(d) * in.g;
      EXPECT_NEAR(law->ksl({1.0, d, in.rho_f, in.mu_f, r.velocity}) * r.velocity / weight, 1.0, 1e-9) << name;
      previous_v = r.velocity;
      re_min = std::min(re_min, r.reynolds);
      re_max = std::max(re_max, r.reynolds);
    }
    EXPECT_LT(re_min, 0.1) << name;
    EXPECT_GT(re_max, 1000) << name;
  }
}

TEST(ParticleFluidSettling, SweepOverParticleDensity) {
  // rho_p from 11 to 1e5 kg/m3 at d = 1 mm: every law settles faster with density.
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    double previous_v = 0;
    for (double rho_p = 11.0; rho_p < 1e5; rho_p *= 1.5) {
      SettlingInput in = kCase;
      in.d_p = 1e-3;
      in.rho_p = rho_p;
      const auto r = terminal_velocity(*law, in);
      EXPECT_GT(r.velocity, previous_v) << name << " rho_p " << rho_p;
      previous_v = r.velocity;
    }
  }
}

TEST(ParticleFluidSettling, LightParticleRisesNeutralOneStays) {
  const auto law = make_drag_law("schiller_naumann");
  SettlingInput heavy = kCase, light = kCase, neutral = kCase;
  heavy.rho_p = 15.0;
  light.rho_p = 5.0;  // same |rho_p - rho_f| = 5
  neutral.rho_p = 10.0;
  EXPECT_NEAR(terminal_velocity(*law, light).velocity, -terminal_velocity(*law, heavy).velocity, 1e-12);
  EXPECT_LT(terminal_velocity(*law, light).velocity, 0.0);
  EXPECT_EQ(terminal_velocity(*law, neutral).velocity, 0.0);
  SettlingInput no_gravity = kCase;
  no_gravity.g = 0;
  EXPECT_EQ(terminal_velocity(*law, no_gravity).velocity, 0.0);
}

TEST(ParticleFluidSettling, BadInputIsAUserError) {
  const auto law = make_drag_law("stokes");
  auto message = [&](SettlingInput in) {
    try {
      terminal_velocity(*law, in);
    } catch (const UserError& e) {
      return std::string(e.what());
    }
    return std::string("no pfc::UserError");
  };
  SettlingInput in = kCase;
  in.d_p = 0;
  EXPECT_THAT(message(in), HasSubstr("particle diameter d_p [m] = 0"));
  in = kCase;
  in.mu_f = -1;
  EXPECT_THAT(message(in), HasSubstr("dynamic viscosity mu_f [Pa s] = -1"));
  in = kCase;
  in.g = -9.81;
  EXPECT_THAT(message(in), HasSubstr("gravity g [m/s2] = -9.81"));
}

}  // namespace
