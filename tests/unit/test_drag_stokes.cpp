// Stokes drag (fluid_adapter/models/src/laws/stokes.cpp): Ksl = 3 pi mu d, the
// reference the other laws reduce to. Hand computations in the comments.
#include <gtest/gtest.h>

#include "pfc/models/drag_law.hpp"

namespace {

using pfc::models::DragInput;
using pfc::models::make_drag_law;

constexpr double kRel = 2e-6;  // the hand values carry 7 significant digits

TEST(DragLawStokes, HandComputedValue) {
  const auto law = make_drag_law("stokes");
  EXPECT_EQ(law->name(), "stokes");
  // d = 1 mm in water (mu = 1e-3 Pa s):
  //   Ksl = 3 pi mu d = 3 * 3.141593 * 1e-3 * 1e-3 = 9.424778e-6 N s/m
  const DragInput in{1.0, 1e-3, 1000.0, 1e-3, 0.01};
  EXPECT_NEAR(law->ksl(in), 9.424778e-6, kRel * 9.424778e-6);
  // The settling case of cases/settling_sphere/README.md (CFDEMcoupling's settling test), d = 100 um, mu = 1e-4 Pa s:
  //   Ksl = 3 pi 1e-4 1e-4 = 9.424778e-8 N s/m
  const DragInput settling{1.0, 100e-6, 10.0, 1e-4, 0.16};
  EXPECT_NEAR(law->ksl(settling), 9.424778e-8, kRel * 9.424778e-8);
}

TEST(DragLawStokes, DependsOnNeitherEpsNorSlipNorDensity) {
  const auto law = make_drag_law("stokes");
  const double reference = law->ksl({1.0, 1e-3, 1000.0, 1e-3, 0.0});
  for (double eps : {1.0, 0.8, 0.4})
    for (double slip : {0.0, 1e-3, 10.0})
      for (double rho : {1.2, 1000.0}) EXPECT_DOUBLE_EQ(law->ksl({eps, 1e-3, rho, 1e-3, slip}), reference);
}

TEST(DragLawStokes, LinearInDiameterAndViscosity) {
  const auto law = make_drag_law("stokes");
  const double base = law->ksl({1.0, 1e-3, 1000.0, 1e-3, 0.0});
  EXPECT_DOUBLE_EQ(law->ksl({1.0, 2e-3, 1000.0, 1e-3, 0.0}), 2 * base);
  EXPECT_DOUBLE_EQ(law->ksl({1.0, 1e-3, 1000.0, 3e-3, 0.0}), 3 * base);
}

}  // namespace
