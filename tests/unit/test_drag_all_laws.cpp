// Properties every registered drag law must have, whatever its formula: a new
// law is covered here as soon as it is in the registry.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::drag_law_names;
using pfc::models::DragInput;
using pfc::models::make_drag_law;
using pfc::models::stokes_ksl;

// Gas-solid (1.2 mm beads in air, as the paper's bubbling bed) and liquid-solid.
struct Fluid {
  const char* what;
  double d_p, rho_f, mu_f;
};
const Fluid kFluids[] = {{"air", 1.2e-3, 1.2, 1.8e-5}, {"water", 1e-3, 1000.0, 1e-3}};
const double kEps[] = {1.0, 0.999, 0.99, 0.95, 0.9, 0.8 + 1e-9, 0.8, 0.8 - 1e-9, 0.7, 0.6, 0.5, 0.45, 0.4, 0.36};

// Slip speed for a slip Reynolds number rho d |u-v| / mu.
double slip_for(const Fluid& f, double re) { return re * f.mu_f / (f.rho_f * f.d_p); }

TEST(DragLawAllLaws, FinitePositiveKslForReFrom0p1To1000AndBeyond) {
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    for (const auto& f : kFluids)
      for (double eps : kEps) {
        EXPECT_GT(law->ksl({eps, f.d_p, f.rho_f, f.mu_f, 0.0}), 0.0) << name << " zero slip eps " << eps;
        for (double log_re = -3; log_re <= 5; log_re += 0.05) {
          const double re = std::pow(10.0, log_re);
          const double k = law->ksl({eps, f.d_p, f.rho_f, f.mu_f, slip_for(f, re)});
          EXPECT_TRUE(std::isfinite(k) && k > 0)
              << name << " " << f.what << " eps " << eps << " Re " << re << ": " << k;
        }
      }
  }
}

TEST(DragLawAllLaws, DragForceGrowsWithSlip) {
  // F = Ksl |u-v| must increase with |u-v|, or a particle would have several
  // terminal velocities and the implicit drag could lose stability.
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    for (const auto& f : kFluids)
      for (double eps : kEps) {
        double previous = 0;
        for (double log_re = -3; log_re <= 5; log_re += 0.01) {
          const double slip = slip_for(f, std::pow(10.0, log_re));
          const double force = law->ksl({eps, f.d_p, f.rho_f, f.mu_f, slip}) * slip;
          EXPECT_GT(force, previous) << name << " " << f.what << " eps " << eps << " Re 10^" << log_re;
          previous = force;
        }
      }
  }
}

TEST(DragLawAllLaws, KslIsContinuousInSlip) {
  // Steps of 0.5 % in Re move Ksl by less than 1 % (Schiller-Naumann's step at
  // Re = 1000 is 0.4 %); the only jumps allowed are in eps (docs/drag-laws.md).
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    for (const auto& f : kFluids)
      for (double eps : kEps) {
        double previous = law->ksl({eps, f.d_p, f.rho_f, f.mu_f, 0.0});
        for (double re = 1e-4; re < 2e4; re *= 1.005) {
          const double k = law->ksl({eps, f.d_p, f.rho_f, f.mu_f, slip_for(f, re)});
          EXPECT_LT(std::fabs(k / previous - 1), 0.01) << name << " " << f.what << " eps " << eps << " Re " << re;
          previous = k;
        }
      }
  }
}

TEST(DragLawAllLaws, SingleSphereCreepingFlowIsNearStokes) {
  // eps = 1, Re -> 0: every law within 5 % of 3 pi mu d (Di Felice's Dallavalle
  // Cd gives 0.96, Koch-Hill's fits 1 exactly, the others 1).
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    for (const auto& f : kFluids) {
      const double ratio = law->ksl({1.0, f.d_p, f.rho_f, f.mu_f, 0.0}) / stokes_ksl(f.mu_f, f.d_p);
      EXPECT_NEAR(ratio, 1.0, 0.05) << name << " " << f.what;
    }
  }
}

TEST(DragLawAllLaws, OneObjectServesManyParticles) {
  // Laws are stateless: the same input gives the same Ksl whatever came before.
  for (const auto& name : drag_law_names()) {
    const auto law = make_drag_law(name);
    const DragInput a{0.55, 1e-3, 1000.0, 1e-3, 0.03};
    const double first = law->ksl(a);
    law->ksl({0.95, 2e-3, 1.2, 1.8e-5, 3.0});
    EXPECT_EQ(law->ksl(a), first) << name;
  }
}

}  // namespace
