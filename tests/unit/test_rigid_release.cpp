// A body held until constraint.release_time
// (rigidbody_service/include/pfc/rigidbody/constraint.hpp): before it the body
// stays at its initial pose at rest, whatever the forces; after it, it moves
// from rest under them. Reference: a constant force gives
// z = z0 - a (t - t_release)^2 / 2 exactly, which velocity Verlet reproduces to
// round-off, also when the release falls inside a step.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pfc/rigidbody/body_config.hpp"
#include "pfc/rigidbody/body_simulation.hpp"

namespace {

using namespace pfc::rigidbody;
namespace fs = std::filesystem;

BodyConfig tube_held_until(const std::string& release_time) {
  const fs::path file = fs::temp_directory_path() / ("pfc-rigid-release-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << "body: {shape: cylinder, radius: 0.012, length: 0.01, density: 1000, position: [0.044, "
                         "0.005, 0.06], orientation: [0.70710678, -0.70710678, 0, 0]}\n"
                         "gravity: [0, 0, -9.81]\n"
                         "constraint: {type: planar, normal: [0, 1, 0], release_time: "
                      << release_time << "}\n";
  BodyConfig c = load_body_config(file.string());
  fs::remove(file);
  return c;
}

TEST(RigidRelease, HeldUntilTheReleaseThenFallsFromRest) {
  // The fluid carries half the weight and pushes sideways; a torque too.
  for (const double release : {0.02, 0.0203}) {  // on a window's end, and inside a step
    const BodyConfig c = tube_held_until(std::to_string(release));
    EXPECT_DOUBLE_EQ(c.constraint.release_time, release);
    BodySimulation body(c);
    Wrench fluid;
    fluid.force = Vector3d(1e-3, 0, 0.5 * c.mass.mass * 9.81);
    fluid.torque = Vector3d(0, 1e-6, 0);
    const Vector3d x0 = body.state().x;
    const double a_z = 0.5 * 9.81, a_x = fluid.force.x() / c.mass.mass;
    double worst = 0;
    for (int k = 1; k <= 80; ++k) {
      body.advance(5e-4, 2, fluid, {});
      const double t = k * 5e-4;
      const RigidState& s = body.state();
      if (t < release - 1e-9) {  // the window's end summed up may cross the release by round-off
        EXPECT_EQ(s.x, x0) << "t = " << t;
        EXPECT_EQ(s.v.norm(), 0.0) << "t = " << t;
        EXPECT_EQ(s.w.norm(), 0.0) << "t = " << t;
        // The guard looks at the window ahead: held in it, nothing can grow.
        if (t + 5e-4 <= release) {
          EXPECT_EQ(body.fluid_acceleration(fluid).norm(), 0.0) << "t = " << t;
        }
        continue;
      }
      const double since = t - release;
      worst = std::max({worst, std::abs(s.x.z() - (x0.z() - 0.5 * a_z * since * since)),
                        std::abs(s.x.x() - (x0.x() + 0.5 * a_x * since * since)), std::abs(s.v.z() + a_z * since)});
      if (since > 1e-9) {
        EXPECT_GT(s.w.norm(), 0.0) << "free: the torque turns it";
      }
    }
    EXPECT_LT(worst, 1e-12) << "release at " << release;
  }
}

}  // namespace
