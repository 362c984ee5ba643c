// Body-wall contact, lubrication and the body's time stepping
// (rigidbody_service/include/pfc/rigidbody/wall_contact.hpp, lubrication.hpp,
// body_simulation.hpp), in process: the restitution over a range of inputs
// against the input (the law allows a tensile normal force at the end of a
// contact), Hertz's contact time and overlap, no contact steps far from walls,
// a cylinder's contact point and elastic bounce, a tube rolling in planar
// motion, rolling resistance, the lubrication formula.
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
constexpr double kPi = 3.14159265358979323846;

BodyConfig config_from(const std::string& yaml) {
  const fs::path file = fs::temp_directory_path() / ("pfc-rigid-contact-" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << yaml;
  BodyConfig c = load_body_config(file.string());
  fs::remove(file);
  return c;
}

std::string sphere_on_floor(double restitution, const std::string& velocity, double friction = 0,
                            const std::string& extra = "") {
  return "body: {shape: sphere, radius: 0.1, density: 2699, position: [0, 0, 0.10002], velocity: " + velocity +
         "}\nwalls: [{name: floor, point: [0, 0, 0], normal: [0, 0, 1]}]\n"
         "contact: {youngs_modulus: 7.0e10, poisson_ratio: 0.33, restitution: " +
         std::to_string(restitution) + ", friction: " + std::to_string(friction) + "}\n" + extra;
}

struct Impact {
  double rebound = 0;  // -v_n after / v_n before
  double contact_time = 0, overlap = 0;
  std::uint64_t contact_steps = 0;
  RigidState end;
};

Impact impact(const BodyConfig& c, double end = 2e-3, double window = 1e-4) {
  BodySimulation body(c);
  Impact r;
  const double v0 = body.state().v.z();
  for (int k = 0; k < static_cast<int>(std::lround(end / window)); ++k) {
    body.advance(window, 1, {}, {});
    r.contact_time += body.row().contact_time;
    r.overlap = std::max(r.overlap, body.row().overlap_max);
  }
  r.end = body.state();
  r.rebound = -r.end.v.z() / v0;
  r.contact_steps = body.contact_steps();
  return r;
}

TEST(RigidContact, RestitutionEqualsTheInputWithTheTensileForceAllowed) {
  for (double e : {0.1, 0.3, 0.5, 0.7, 0.9, 1.0}) {
    const Impact r = impact(config_from(sphere_on_floor(e, "[0, 0, -0.2]")));
    std::printf("restitution %.2f: rebound ratio %.5f (error %+.3f%%)\n", e, r.rebound, 100 * (r.rebound / e - 1));
    EXPECT_NEAR(r.rebound / e, 1, 0.01) << "e = " << e;
  }
}

TEST(RigidContact, ElasticImpactMatchesHertz) {
  const BodyConfig c = config_from(sphere_on_floor(1.0, "[0, 0, -0.2]"));
  const Impact r = impact(c);
  // Hertz (rigid plane), from the inputs: E* = E / (1 - nu^2), m* = m, R* = R.
  const double m = 2699 * 4.0 / 3.0 * kPi * 1e-3, e_star = 7.0e10 / (1 - 0.33 * 0.33), v = 0.2, radius = 0.1;
  const double t_c = 2.868 * std::pow(m * m / (radius * e_star * e_star * v), 0.2);
  const double d_max = std::pow(15 * m * v * v / (16 * e_star * std::sqrt(radius)), 0.4);
  EXPECT_NEAR(r.contact_time / t_c, 1, 0.02);
  EXPECT_NEAR(r.overlap / d_max, 1, 0.02);
}

TEST(RigidContact, NoContactStepsFarFromEveryWall) {
  // 0.1 m above the floor at 0.2 m/s: the wall is out of reach for 0.5 s.
  std::string yaml = sphere_on_floor(0.5, "[0, 0, -0.2]");
  yaml.replace(yaml.find("0.10002"), 7, "0.2");
  const Impact r = impact(config_from(yaml), 0.1, 1e-3);
  EXPECT_EQ(r.contact_steps, 0u);
  EXPECT_NEAR(r.end.x.z(), 0.2 - 0.02, 1e-12);
}

TEST(RigidContact, ACylinderTouchesWithItsLowestRimPoint) {
  ContactShape shape{ContactShape::Kind::cylinder, 0.1, 0.4};
  RigidState s;
  s.x = Vector3d(0, 0, 1);
  // Axis tilted by 30 degrees about y: the lower end face's rim point lies lowest.
  s.q = Quaterniond(Eigen::AngleAxisd(kPi / 6, Vector3d::UnitY()));
  const Wall floor{"floor", Vector3d::Zero(), Vector3d::UnitZ()};
  const WallProximity p = proximity(shape, s, floor);
  EXPECT_NEAR(p.gap, 1 - 0.2 * std::cos(kPi / 6) - 0.1 * std::sin(kPi / 6), 1e-12);
  // Axis along the normal: the centre of the lower face.
  s.q = Quaterniond::Identity();
  EXPECT_NEAR(proximity(shape, s, floor).gap, 0.8, 1e-12);
  EXPECT_NEAR((proximity(shape, s, floor).point - Vector3d(0, 0, 0.8)).norm(), 0, 1e-12);
  // Axis parallel to the floor (a tube lying on it): the point below the centre.
  s.q = Quaterniond(Eigen::AngleAxisd(kPi / 2, Vector3d::UnitX()));
  EXPECT_NEAR((proximity(shape, s, floor).point - Vector3d(0, 0, 0.9)).norm(), 0, 1e-12);
}

TEST(RigidContact, ATubeInPlanarMotionRollsDownASlope) {
  // A cylinder whose axis is the planar constraint's normal (y), released on
  // a 20-degree slope with enough friction to roll: a solid cylinder rolls
  // without slipping with a = g sin(theta) / (1 + 1/2).
  const double theta = 20.0 * kPi / 180;
  const std::string yaml =
      "body: {shape: cylinder, radius: 0.05, length: 0.2, density: 1000, position: [0, 0, 0.05], orientation: "
      "[0.7071067811865476, 0.7071067811865476, 0, 0]}\n"
      "gravity: [" +
      std::to_string(9.81 * std::sin(theta)) + ", 0, " + std::to_string(-9.81 * std::cos(theta)) +
      "]\n"
      "constraint: {type: planar, normal: [0, 1, 0]}\n"
      "walls: [{name: slope, point: [0, 0, 0], normal: [0, 0, 1]}]\n"
      "contact: {youngs_modulus: 1.0e8, poisson_ratio: 0.3, restitution: 0.5, friction: 0.8}\n";
  BodySimulation sim(config_from(yaml));
  for (int k = 0; k < 500; ++k) sim.advance(1e-3, 1, {}, {});
  const double a = 9.81 * std::sin(theta) / 1.5;
  std::printf("tube on a slope: v = %.5f m/s after 0.5 s, rolling without slip gives %.5f\n", sim.state().v.x(),
              a * 0.5);
  EXPECT_NEAR(sim.state().v.x() / (a * 0.5), 1, 0.005);
  EXPECT_NEAR(sim.state().w.y() * 0.05 / sim.state().v.x(), 1, 0.02) << "rolling without slip";
  EXPECT_NEAR(sim.state().w.x(), 0, 1e-12);
  EXPECT_NEAR(sim.state().x.y(), 0, 1e-12);
}

TEST(RigidContact, RollingResistanceStopsARollingSphere) {
  // A sphere resting on the floor under gravity, rolling at 0.05 m/s: with
  // mu_r the torque mu_r R F_n = mu_r R m g decelerates it; rolling without
  // slip, a = -(5/7) mu_r g.
  const std::string body =
      "body: {shape: sphere, radius: 0.01, density: 2500, position: [0, 0, 0.01], velocity: [0.05, 0, 0], "
      "angular_velocity: [0, 5, 0]}\ngravity: [0, 0, -9.81]\n"
      "walls: [{name: floor, point: [0, 0, 0], normal: [0, 0, 1]}]\n"
      "contact: {youngs_modulus: 1.0e8, poisson_ratio: 0.3, restitution: 0.3, friction: 0.5, rolling_friction: "
      "0.02}\n";
  BodySimulation sim(config_from(body));
  const double window = 1e-3;
  double stop = -1;
  for (int k = 0; k < 1000 && stop < 0; ++k) {
    sim.advance(window, 1, {}, {});
    if (sim.state().v.x() <= 1e-4) stop = sim.time();
  }
  const double expected = 0.05 / (5.0 / 7.0 * 0.02 * 9.81);
  std::printf("rolling resistance: stopped after %.4f s, rolling without slip gives %.4f s\n", stop, expected);
  EXPECT_NEAR(stop / expected, 1, 0.02) << "stopped at " << stop << " s, expected " << expected;
}

TEST(RigidContact, LubricationFollowsTheLeadingOrderFormula) {
  Lubrication lub{0.058, 7.5e-4, 1e-5};
  const double r = 0.0075;
  EXPECT_EQ(lub.coefficient(r, 7.5e-4), 0.0);  // zero where it takes over
  EXPECT_EQ(lub.coefficient(r, 1e-3), 0.0);
  const double h = 2e-4;
  EXPECT_NEAR(lub.coefficient(r, h), 6 * kPi * 0.058 * r * r * (1 / h - 1 / 7.5e-4), 1e-12);
  EXPECT_DOUBLE_EQ(lub.coefficient(r, 1e-6), lub.coefficient(r, 1e-5));  // capped at min_gap
  const Vector3d f = lub.force(r, h, -0.01, Vector3d::UnitZ());          // approaching: pushed back
  EXPECT_GT(f.z(), 0);
}

TEST(RigidContact, LubricationSlowsTheApproachToAWall) {
  // A sphere falls 1 mm onto the floor; with lubrication below 0.75 mm it
  // arrives later and at a fraction of the speed.
  const std::string base =
      "body: {shape: sphere, radius: 0.0075, density: 1120, position: [0, 0, 0.0085]}\n"
      "walls: [{name: floor, point: [0, 0, 0], normal: [0, 0, 1]}]\n"
      "contact: {youngs_modulus: 1.0e8, poisson_ratio: 0.3, restitution: 0.9}\n"
      "gravity: [0, 0, -9.81]\n";
  struct Arrival {
    double time = 99, speed = 0;  // the first window with contact; the speed at the window before
  };
  auto arrival = [](const BodyConfig& c) {
    BodySimulation sim(c);
    Arrival a;
    for (int k = 0; k < 2000; ++k) {
      const double speed = -sim.state().v.z();
      sim.advance(1e-3, 1, {}, {});
      if (sim.row().overlap_max > 0) return Arrival{sim.time(), speed};
    }
    return a;
  };
  const Arrival dry = arrival(config_from(base));
  const Arrival wet =
      arrival(config_from(base + "lubrication: {viscosity: 0.058, below_gap: 0.00075, min_gap: 1.0e-5}\n"));
  std::printf("falling 1 mm: dry contact at %.3f s from %.4f m/s, lubricated at %.3f s from %.4f m/s\n", dry.time,
              dry.speed, wet.time, wet.speed);
  EXPECT_NEAR(dry.time, std::sqrt(2 * 0.001 / 9.81), 1e-3);
  EXPECT_GT(wet.time, dry.time);
  EXPECT_LT(wet.speed, 0.5 * dry.speed);
}

TEST(RigidContact, ATiltedCylinderBouncesElasticallyAndStartsToTurn) {
  // Frictionless and elastic (e = 1), gravity off: the rim contact's force
  // comes from the overlap's potential, so the kinetic energy after the
  // bounce equals the energy before; the off-centre contact turns the body.
  const std::string yaml =
      "body: {shape: cylinder, radius: 0.05, length: 0.2, density: 1000, position: [0, 0, 0.1122], orientation: "
      "[0.9659258262890683, 0, 0.25881904510252074, 0], velocity: [0, 0, -1]}\n"
      "walls: [{name: floor, point: [0, 0, 0], normal: [0, 0, 1]}]\n"
      "contact: {youngs_modulus: 1.0e8, poisson_ratio: 0.3, restitution: 1.0}\n";
  const BodyConfig c = config_from(yaml);
  BodySimulation sim(c);
  auto energy = [&](const RigidState& s) {
    const Vector3d w_body = s.q.conjugate() * s.w;
    return 0.5 * c.mass.mass * s.v.squaredNorm() + 0.5 * w_body.dot(c.mass.principal_inertia.cwiseProduct(w_body));
  };
  const double before = energy(sim.state());
  for (int k = 0; k < 100; ++k) sim.advance(1e-3, 1, {}, {});
  const double after = energy(sim.state());
  std::printf("tilted cylinder: kinetic energy after/before %.6f, spin %.3f rad/s, v_z %.4f m/s\n", after / before,
              sim.state().w.y(), sim.state().v.z());
  EXPECT_GT(sim.row().gap, 0);
  EXPECT_GT(sim.state().v.z(), 0);
  EXPECT_GT(std::abs(sim.state().w.y()), 1.0);
  EXPECT_NEAR(after / before, 1, 1e-3);
}

}  // namespace
