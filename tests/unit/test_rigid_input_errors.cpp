// pfc-rigidbody's input file (rigidbody_service/include/pfc/rigidbody/body_config.hpp):
// each bad input is one UserError, before any window, naming the file, the
// key and the fix. Also: prescribed motion (values and derivatives of the
// expressions), the instability guard's messages and received forces that
// are not finite.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pfc/core/user_error.hpp"
#include "pfc/rigidbody/body_config.hpp"
#include "pfc/rigidbody/instability_guard.hpp"
#include "pfc/rigidbody/received_forces.hpp"
#include "pfc/rigidbody/stl_mesh.hpp"

namespace {

using namespace pfc::rigidbody;
namespace fs = std::filesystem;

fs::path folder() {
  const fs::path d = fs::temp_directory_path() / ("pfc-rigid-input-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

fs::path write(const std::string& yaml) {
  const fs::path file = folder() / "body.yaml";
  std::ofstream(file) << yaml;
  return file;
}

const std::string kSphere =
    "body: {shape: sphere, radius: 0.1, density: 2699, position: [0, 0, 0.2]}\n"
    "walls: [{name: floor, point: [0, 0, 0], normal: [0, 0, 1]}]\n";
const std::string kContact =
    "contact: {youngs_modulus: 7.0e10, poisson_ratio: 0.33, restitution: 0.5, friction: 0.3}\n";

// The message of the UserError that loading `yaml` gives; fails when it loads.
std::string error_of(const std::string& yaml) {
  const fs::path file = write(yaml);
  try {
    load_body_config(file.string());
  } catch (const pfc::UserError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file.string()), std::string::npos) << "the message names the file: " << msg;
    return msg;
  }
  ADD_FAILURE() << "accepted:\n" << yaml;
  return "";
}

void expect_in(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

TEST(RigidInputErrors, AValidFileLoads) {
  const BodyConfig c = load_body_config(write(kSphere + kContact).string());
  EXPECT_EQ(c.walls.size(), 1u);
  EXPECT_NEAR(c.mass.mass, 2699 * 4.0 / 3.0 * M_PI * 1e-3, 1e-9);
  EXPECT_EQ(c.trajectory, (folder() / "trajectory.csv").string());
}

TEST(RigidInputErrors, ABodyIntersectingAWallAtStart) {
  std::string yaml = kSphere + kContact;
  yaml.replace(yaml.find("0.2]"), 3, "0.05");
  const std::string msg = error_of(yaml);
  expect_in(msg, "walls[0]");
  expect_in(msg, "intersects wall 'floor' at t = 0 (by 0.05 m)");
  expect_in(msg, "move body.position");
}

TEST(RigidInputErrors, AnStlThatIsNotClosed) {
  TriangleMesh mesh;
  mesh.vertices = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0), Vector3d(0, 0, 1)};
  mesh.triangles = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}};  // a tetrahedron without its slanted face
  const fs::path stl = folder() / "open.stl";
  write_stl(mesh, stl.string(), false);
  const std::string msg = error_of("body: {shape: stl, file: open.stl, density: 1000, position: [0, 0, 1]}\n");
  expect_in(msg, stl.string());
  expect_in(msg, "not closed: 3 edges are not shared by exactly two triangles");
}

TEST(RigidInputErrors, AnInertiaThatIsNotPositiveDefinite) {
  // A closed surface that encloses nothing: two triangles back to back.
  TriangleMesh flat;
  flat.vertices = {Vector3d(0, 0, 0), Vector3d(1, 0, 0), Vector3d(0, 1, 0)};
  flat.triangles = {{0, 1, 2}, {0, 2, 1}};
  write_stl(flat, (folder() / "flat.stl").string(), true);
  expect_in(error_of("body: {shape: stl, file: flat.stl, density: 1000, position: [0, 0, 1]}\n"), "encloses no volume");
  // A mass of zero gives a zero inertia.
  expect_in(error_of("body: {shape: sphere, radius: 0.1, mass: 0, position: [0, 0, 1]}\n"), "body.mass");
}

TEST(RigidInputErrors, APrescribedMotionWithAnUnknownVariable) {
  const std::string msg = error_of(
      "body: {shape: sphere, radius: 0.1, density: 1000}\n"
      "constraint: {type: prescribed, position: [\"0\", \"0\", \"0.5 - 0.1*time\"]}\n");
  expect_in(msg, "constraint.position[2]");
  expect_in(msg, "unknown variable 'time'");
  expect_in(msg, "the only variable of a prescribed motion is the time t");
  expect_in(error_of("body: {shape: sphere, radius: 0.1, density: 1000}\n"
                     "constraint: {type: prescribed, position: [\"0\", \"0\", \"1\"], angle: \"w*t\"}\n"),
            "constraint.angle: unknown variable 'w'");
  expect_in(error_of("body: {shape: sphere, radius: 0.1, density: 1000}\n"
                     "constraint: {type: prescribed, position: [\"0\", \"0\", \"(1\"]}\n"),
            "does not parse");
}

TEST(RigidInputErrors, ContactParametersOutOfRange) {
  auto with = [&](const std::string& key, const std::string& value) {
    std::string contact = kContact;
    const auto at = contact.find(key + ": ");
    const auto end = contact.find_first_of(",}", at);
    contact.replace(at, end - at, key + ": " + value);
    return error_of(kSphere + contact);
  };
  expect_in(with("youngs_modulus", "-7.0e10"), "contact.youngs_modulus: -7e+10 must be positive");
  expect_in(with("restitution", "0"), "contact.restitution: 0 is outside (0, 1]");
  expect_in(with("restitution", "1.2"), "contact.restitution: 1.2 is outside (0, 1]");
  expect_in(with("friction", "-0.1"), "contact.friction: -0.1 must be zero or positive");
  expect_in(with("poisson_ratio", "0.6"), "contact.poisson_ratio: 0.6 is outside (-1, 0.5)");
  expect_in(error_of(kSphere), "walls need the contact parameters");
}

TEST(RigidInputErrors, UnknownKeys) {
  std::string msg = error_of(kSphere + kContact + "gravty: [0, 0, -9.81]\n");
  expect_in(msg, "unknown key 'gravty'");
  expect_in(msg, "the keys here are body, gravity");
  msg = error_of("body: {shape: sphere, radius: 0.1, densty: 1000, position: [0, 0, 1]}\n");
  expect_in(msg, ":1: body.densty: unknown key 'densty' in body");
  expect_in(error_of(kSphere + "contact: {youngs_modulus: 7.0e10, poisson_ratio: 0.33, restitution: 0.5, mu: 1}\n"),
            "contact.mu: unknown key 'mu'");
  // A key of another constraint type.
  expect_in(error_of(kSphere + kContact + "constraint: {type: line, normal: [0, 0, 1]}\n"),
            "constraint.normal: unknown key 'normal' in constraint");
}

TEST(RigidInputErrors, OtherMistakes) {
  expect_in(error_of("body: {shape: sphere, density: 1000, position: [0, 0, 1]}\n"), "body.radius: missing");
  expect_in(error_of(kSphere + "contact: {poisson_ratio: 0.33, restitution: 0.5}\n"),
            "contact.youngs_modulus: missing");
  expect_in(error_of("body: {shape: cone, radius: 0.1, density: 1000, position: [0, 0, 1]}\n"),
            "'cone' is not a shape");
  expect_in(error_of("body: {shape: sphere, radius: 0.1, density: 1000, mass: 1, position: [0, 0, 1]}\n"),
            "exactly one of density");
  expect_in(error_of("body: {shape: sphere, radius: 0.1, density: 1000, position: [0, 0, 1], velocity: [1, 0, 0]}\n"
                     "constraint: {type: line, direction: [0, 0, 1]}\n"),
            "components the line constraint does not allow");
  expect_in(error_of("body: {shape: box, size: [1, 1, 1], density: 1000, position: [0, 0, 1]}\n"
                     "walls: [{point: [0, 0, 0], normal: [0, 0, 1]}]\n" +
                     kContact),
            "wall contact is for sphere and cylinder bodies");
  expect_in(error_of("body: {shape: sphere, radius: 0.1, density: 1000, position: [0, 0, 1], orientation: [1, 1, 0, "
                     "0]}\n"),
            "not 1: give a unit quaternion");
}

TEST(RigidInputErrors, AReleaseTimeItCannotHonour) {
  const std::string held = kSphere + kContact + "constraint: {type: fixed, release_time: 0.1}\n";
  std::string msg = error_of(held);
  expect_in(msg, "constraint.release_time: a fixed body is never released");
  expect_in(msg, "release_time is for free, planar and line bodies");
  expect_in(error_of(kSphere + kContact + "constraint: {release_time: -0.1}\n"),
            "constraint.release_time: -0.1 must be zero or positive");
  std::string moving = kSphere + kContact + "constraint: {type: free, release_time: 0.1}\n";
  moving.replace(moving.find("0.2]}"), 5, "0.2], velocity: [0, 0, -1]}");
  msg = error_of(moving);
  expect_in(msg, "held at rest until t = 0.1 s, so it cannot start with body.velocity");
}

TEST(RigidPrescribedMotion, PositionsAndVelocitiesFollowTheExpressions) {
  const BodyConfig c = load_body_config(
      write("body: {shape: sphere, radius: 0.1, density: 1000}\n"
            "constraint: {type: prescribed, position: [\"0.1*sin(10*t)\", \"0\", \"1 - 0.05*t^2\"], angle: "
            "\"2*t\", axis: [0, 0, 1]}\n")
          .string());
  const RigidState s = c.constraint.prescribed_state(0.3, Quaterniond::Identity());
  EXPECT_NEAR(s.x.x(), 0.1 * std::sin(3.0), 1e-14);
  EXPECT_NEAR(s.x.z(), 1 - 0.05 * 0.09, 1e-14);
  EXPECT_NEAR(s.v.x(), std::cos(3.0), 1e-7);  // numerical derivative
  EXPECT_NEAR(s.v.z(), -0.1 * 0.3, 1e-7);
  EXPECT_NEAR(s.w.z(), 2.0, 1e-7);
  EXPECT_NEAR(Eigen::AngleAxisd(s.q).angle(), 0.6, 1e-12);
  EXPECT_NEAR(c.initial_state().x.z(), 1.0, 1e-14);
}

TEST(RigidInstabilityGuard, AGrowingOscillationStopsTheRunNamingItsSyncPoint) {
  InstabilityGuard guard(GuardSettings{});
  Vector3d a(0, 0, 2.0);
  try {
    for (std::uint64_t k = 0; k < 20; ++k, a *= -1.3) guard.check(k, a);
    FAIL() << "not stopped";
  } catch (const pfc::UserError& e) {
    const std::string msg = e.what();
    expect_in(msg, "sync point 6:");
    expect_in(msg, "changed sign with a growing magnitude 6 windows in a row");
    expect_in(msg, "use a denser body");
  }
}

TEST(RigidInstabilityGuard, ASteadyOrDecayingOscillationPasses) {
  InstabilityGuard guard(GuardSettings{});
  Vector3d a(0, 0, 50.0);
  for (std::uint64_t k = 0; k < 100; ++k, a *= -0.9) EXPECT_NO_THROW(guard.check(k, a));
  for (std::uint64_t k = 100; k < 200; ++k) EXPECT_NO_THROW(guard.check(k, Vector3d(0, 0, k % 2 ? 3.0 : -3.0)));
}

TEST(RigidInstabilityGuard, AnAccelerationAboveTheBoundStopsTheRun) {
  InstabilityGuard guard(GuardSettings{});
  expect_in(
      [&] {
        try {
          guard.check(42, Vector3d(0, 0, 2000));
        } catch (const pfc::UserError& e) {
          return std::string(e.what());
        }
        return std::string();
      }(),
      "sync point 42: the body's acceleration from the received forces is 2000 m/s2, above "
      "guard.max_acceleration = 1000 m/s2");
}

TEST(RigidReceivedForces, ANonFiniteTractionIsAnErrorNamingFieldColumnAndSyncPoint) {
  const double good[6] = {1, 2, 3, 4, 5, 6};
  const Wrench w = wrench_from_field(good, 6, "body_traction", 3);
  EXPECT_EQ(w.force, Vector3d(1, 2, 3));
  EXPECT_EQ(w.torque, Vector3d(4, 5, 6));
  const double bad[6] = {1, 2, 3, 4, std::nan(""), 6};
  try {
    wrench_from_field(bad, 6, "body_traction", 17);
    FAIL() << "a NaN was accepted";
  } catch (const pfc::UserError& e) {
    expect_in(e.what(), "sync point 17: field body_traction holds a non-finite value (Ty = nan)");
  }
  EXPECT_THROW(wrench_from_field(good, 5, "contact_forces", 0), pfc::UserError);
}

}  // namespace
