#include "pfc/rigidbody/body_config.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "pfc/core/user_error.hpp"
#include "pfc/rigidbody/stl_mesh.hpp"

namespace pfc::rigidbody {

namespace {

namespace fs = std::filesystem;

// Reads values out of the input file; every failure names file, line and key.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& message) const {
    const int line = node.IsDefined() ? node.Mark().line + 1 : 0;
    throw UserError(line > 0 ? fmt::format("{}:{}: {}: {}", file_, line, key, message)
                             : fmt::format("{}: {}: {}", file_, key, message));
  }

  // `map` is a mapping whose keys are all in `allowed`.
  void only(const YAML::Node& map, const std::string& key, const std::vector<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, key, fmt::format("expected a mapping with keys {}", fmt::join(allowed, ", ")));
    for (const auto& item : map) {
      const std::string name = item.first.as<std::string>();
      if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
        fail(item.first, key.empty() ? name : key + "." + name,
             fmt::format("unknown key '{}'{}; the keys here are {}", name, key.empty() ? "" : " in " + key,
                         fmt::join(allowed, ", ")));
    }
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsDefined()) fail(node, key, "missing: give a number");
    if (!node.IsScalar()) fail(node, key, "expected a number");
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, key, fmt::format("'{}' is not a number", node.Scalar()));
    }
  }
  double positive(const YAML::Node& node, const std::string& key, const std::string& unit) const {
    const double v = number(node, key);
    if (!(v > 0) || !std::isfinite(v)) fail(node, key, fmt::format("{:g} must be positive [{}]", v, unit));
    return v;
  }
  double at_least_zero(const YAML::Node& node, const std::string& key) const {
    const double v = number(node, key);
    if (!(v >= 0) || !std::isfinite(v)) fail(node, key, fmt::format("{:g} must be zero or positive", v));
    return v;
  }
  Eigen::VectorXd numbers(const YAML::Node& node, const std::string& key, int count) const {
    if (!node.IsDefined()) fail(node, key, fmt::format("missing: give a list of {} numbers", count));
    if (!node.IsSequence() || static_cast<int>(node.size()) != count)
      fail(node, key,
           fmt::format("expected a list of {} numbers, e.g. [{}]", count, count == 4 ? "1, 0, 0, 0" : "0, 0, 0"));
    Eigen::VectorXd v(count);
    for (int i = 0; i < count; ++i) v[i] = number(node[static_cast<std::size_t>(i)], fmt::format("{}[{}]", key, i));
    return v;
  }
  Vector3d vector3(const YAML::Node& node, const std::string& key) const { return numbers(node, key, 3); }
  Vector3d unit(const YAML::Node& node, const std::string& key) const {
    const Vector3d v = vector3(node, key);
    if (!(v.norm() > 0)) fail(node, key, "the direction [0, 0, 0] has no direction: give a non-zero vector");
    return v.normalized();
  }
  std::string text(const YAML::Node& node, const std::string& key) const {
    if (!node.IsDefined()) fail(node, key, "missing");
    if (!node.IsScalar()) fail(node, key, "expected a text");
    return node.Scalar();
  }
  std::string where(const YAML::Node& node, const std::string& key) const {
    return node.IsDefined() ? fmt::format("{}:{}: {}", file_, node.Mark().line + 1, key) : file_ + ": " + key;
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

void read_body(const Reader& in, const YAML::Node& body, const fs::path& folder, BodyConfig& c, bool prescribed) {
  in.only(body, "body",
          {"shape", "radius", "length", "size", "file", "density", "mass", "position", "orientation", "velocity",
           "angular_velocity"});
  const std::string shape = body["shape"] ? in.text(body["shape"], "body.shape") : "";
  auto forbid = [&](const char* key, const std::string& why) {
    if (body[key]) in.fail(body[key], fmt::format("body.{}", key), why);
  };
  if (shape == "sphere") {
    c.shape = Shape::sphere;
    c.radius = in.positive(body["radius"], "body.radius", "m");
    forbid("length", "a sphere has no length: remove it");
    forbid("size", "a sphere has no size: remove it (radius gives it)");
    forbid("file", "only shape: stl reads a file");
  } else if (shape == "cylinder") {
    c.shape = Shape::cylinder;
    c.radius = in.positive(body["radius"], "body.radius", "m");
    c.length = in.positive(body["length"], "body.length", "m");
    forbid("size", "a cylinder has radius and length, no size");
    forbid("file", "only shape: stl reads a file");
  } else if (shape == "box") {
    c.shape = Shape::box;
    c.size = in.vector3(body["size"], "body.size");
    if (!(c.size.minCoeff() > 0)) in.fail(body["size"], "body.size", "every edge length must be positive [m]");
    forbid("radius", "a box has size, no radius");
    forbid("length", "a box has size, no length");
    forbid("file", "only shape: stl reads a file");
  } else if (shape == "stl") {
    c.shape = Shape::stl;
    const fs::path file = in.text(body["file"], "body.file");
    c.stl_file = (file.is_absolute() ? file : folder / file).lexically_normal().string();
    forbid("radius", "an STL body's size comes from its file");
    forbid("length", "an STL body's size comes from its file");
    forbid("size", "an STL body's size comes from its file");
  } else {
    in.fail(body["shape"], "body.shape",
            fmt::format("'{}' is not a shape; choose sphere, cylinder, box or stl", shape));
  }
  if (body["density"].IsDefined() == body["mass"].IsDefined())
    in.fail(body, "body", "give exactly one of density [kg/m3] and mass [kg]");
  const double density = body["density"] ? in.positive(body["density"], "body.density", "kg/m3") : 1.0;
  switch (c.shape) {
    case Shape::sphere: c.mass = sphere_mass(c.radius, density); break;
    case Shape::cylinder: c.mass = cylinder_mass(c.radius, c.length, density); break;
    case Shape::box: c.mass = box_mass(c.size, density); break;
    case Shape::stl: try { c.mass = solid_mass(read_stl(c.stl_file), density, c.stl_file);
      } catch (const UserError& e) {
        throw UserError(fmt::format("{}: {}", in.where(body["file"], "body.file"), e.what()));
      }
      break;
  }
  if (body["mass"]) c.mass = with_mass(c.mass, in.positive(body["mass"], "body.mass", "kg"));
  if (prescribed) {
    if (body["position"])
      in.fail(body["position"], "body.position",
              "a prescribed body's position comes from constraint.position: remove body.position");
  } else {
    if (!body["position"])
      in.fail(body, "body.position", "missing: give the centre of mass at t = 0, e.g. position: [0, 0, 0.1] [m]");
    c.position = in.vector3(body["position"], "body.position");
  }
  if (body["orientation"]) {
    const Eigen::VectorXd q = in.numbers(body["orientation"], "body.orientation", 4);
    if (!(q.norm() > 0)) in.fail(body["orientation"], "body.orientation", "a zero quaternion is no rotation");
    if (std::abs(q.norm() - 1) > 1e-6)
      in.fail(body["orientation"], "body.orientation",
              fmt::format("the quaternion's norm is {:.9g}, not 1: give a unit quaternion, scalar first", q.norm()));
    c.orientation = Quaterniond(q[0], q[1], q[2], q[3]).normalized();
  }
  if (body["velocity"]) c.velocity = in.vector3(body["velocity"], "body.velocity");
  if (body["angular_velocity"]) c.angular_velocity = in.vector3(body["angular_velocity"], "body.angular_velocity");
}

void read_constraint(const Reader& in, const YAML::Node& node, BodyConfig& c) {
  if (!node) return;
  const std::string type = node["type"] ? in.text(node["type"], "constraint.type") : "free";
  const auto t = constraint_from_name(type);
  if (!t)
    in.fail(node["type"], "constraint.type",
            fmt::format("'{}' is not a constraint; choose free, fixed, planar, line or prescribed", type));
  c.constraint.type = *t;
  if (const YAML::Node release = node["release_time"]) {
    if (*t == ConstraintType::fixed || *t == ConstraintType::prescribed)
      in.fail(release, "constraint.release_time",
              fmt::format("a {} body is never released: release_time is for free, planar and line bodies; remove "
                          "it, or change constraint.type",
                          type));
    c.constraint.release_time = in.at_least_zero(release, "constraint.release_time");
  }
  switch (*t) {
    case ConstraintType::free: in.only(node, "constraint", {"type", "release_time"}); break;
    case ConstraintType::fixed: in.only(node, "constraint", {"type"}); break;
    case ConstraintType::planar:
      in.only(node, "constraint", {"type", "normal", "release_time"});
      c.constraint.normal = in.unit(node["normal"], "constraint.normal");
      break;
    case ConstraintType::line:
      in.only(node, "constraint", {"type", "direction", "release_time"});
      c.constraint.direction = in.unit(node["direction"], "constraint.direction");
      break;
    case ConstraintType::prescribed: {
      in.only(node, "constraint", {"type", "position", "angle", "axis"});
      auto motion = std::make_shared<PrescribedMotion>(
          PrescribedMotion{{}, MotionExpression("0", "constraint.angle"), Vector3d::UnitZ()});
      const YAML::Node pos = node["position"];
      if (!pos.IsSequence() || pos.size() != 3)
        in.fail(pos, "constraint.position", "expected three expressions of t, e.g. [\"0\", \"0\", \"0.1 - 0.05*t\"]");
      for (std::size_t i = 0; i < 3; ++i) {
        const std::string key = fmt::format("constraint.position[{}]", i);
        motion->position.emplace_back(in.text(pos[i], key), in.where(pos[i], key));
      }
      if (node["angle"])
        motion->angle =
            MotionExpression(in.text(node["angle"], "constraint.angle"), in.where(node["angle"], "constraint.angle"));
      if (node["axis"]) motion->axis = in.unit(node["axis"], "constraint.axis");
      c.constraint.prescribed = motion;
      break;
    }
  }
}

void read_contact(const Reader& in, const YAML::Node& node, BodyConfig& c) {
  in.only(node, "contact",
          {"youngs_modulus", "poisson_ratio", "wall_youngs_modulus", "wall_poisson_ratio", "restitution", "friction",
           "rolling_friction"});
  ContactLaw law;
  law.youngs_modulus = in.positive(node["youngs_modulus"], "contact.youngs_modulus", "Pa");
  auto poisson = [&](const char* key) {
    const double nu = in.number(node[key], fmt::format("contact.{}", key));
    if (!(nu > -1 && nu < 0.5))
      in.fail(node[key], fmt::format("contact.{}", key), fmt::format("{:g} is outside (-1, 0.5)", nu));
    return nu;
  };
  law.poisson_ratio = poisson("poisson_ratio");
  if (node["wall_youngs_modulus"]) {
    law.wall_youngs_modulus = in.positive(node["wall_youngs_modulus"], "contact.wall_youngs_modulus", "Pa");
    law.wall_poisson_ratio = poisson("wall_poisson_ratio");
  } else if (node["wall_poisson_ratio"]) {
    in.fail(node["wall_poisson_ratio"], "contact.wall_poisson_ratio",
            "given without contact.wall_youngs_modulus (no modulus: a rigid wall): add the modulus or remove it");
  }
  law.restitution = in.number(node["restitution"], "contact.restitution");
  if (!(law.restitution > 0 && law.restitution <= 1))
    in.fail(node["restitution"], "contact.restitution",
            fmt::format("{:g} is outside (0, 1]: the coefficient of restitution is the ratio of rebound to impact "
                        "normal speed",
                        law.restitution));
  law.friction = node["friction"] ? in.at_least_zero(node["friction"], "contact.friction") : 0.0;
  law.rolling_friction =
      node["rolling_friction"] ? in.at_least_zero(node["rolling_friction"], "contact.rolling_friction") : 0.0;
  c.contact = law;
}

}  // namespace

ContactShape BodyConfig::contact_shape() const {
  ContactShape s;
  s.kind = shape == Shape::cylinder ? ContactShape::Kind::cylinder : ContactShape::Kind::sphere;
  s.radius = radius;
  s.length = length;
  return s;
}

RigidState BodyConfig::initial_state() const {
  RigidState s;
  if (constraint.type == ConstraintType::prescribed) {
    s = constraint.prescribed_state(0, orientation * mass.to_principal);
    return s;
  }
  s.x = position;
  s.q = (orientation * mass.to_principal).normalized();
  s.v = velocity;
  s.w = angular_velocity;
  return s;
}

BodyConfig load_body_config(const std::string& path) {
  BodyConfig c;
  c.path = path;
  const Reader in(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw UserError(fmt::format("{}: cannot read the body input file (--input): check the path", path));
  } catch (const YAML::Exception& e) {
    throw UserError(fmt::format("{}:{}: not valid YAML: {}", path, e.mark.line + 1, e.msg));
  }
  in.only(root, "", {"body", "gravity", "constraint", "walls", "contact", "lubrication", "guard", "output"});
  const fs::path folder = fs::absolute(path).parent_path();
  read_constraint(in, root["constraint"], c);
  if (!root["body"]) in.fail(root, "body", "missing: describe the body (shape, size, density or mass, position)");
  read_body(in, root["body"], folder, c, c.constraint.type == ConstraintType::prescribed);
  if (root["gravity"]) c.gravity = in.vector3(root["gravity"], "gravity");

  if (const YAML::Node walls = root["walls"]) {
    if (!walls.IsSequence())
      in.fail(walls, "walls", "expected a list of planes: - {name: floor, point: [0, 0, 0], normal: [0, 0, 1]}");
    for (std::size_t i = 0; i < walls.size(); ++i) {
      const std::string key = fmt::format("walls[{}]", i);
      in.only(walls[i], key, {"name", "point", "normal"});
      Wall w;
      w.name = walls[i]["name"] ? in.text(walls[i]["name"], key + ".name") : key;
      w.point = in.vector3(walls[i]["point"], key + ".point");
      w.normal = in.unit(walls[i]["normal"], key + ".normal");
      c.walls.push_back(w);
    }
  }
  const bool contact_shape = c.shape == Shape::sphere || c.shape == Shape::cylinder;
  if (!c.walls.empty() && !contact_shape)
    in.fail(root["walls"], "walls",
            "wall contact is for sphere and cylinder bodies: remove the walls or change body.shape");
  if (root["contact"]) {
    if (c.walls.empty())
      in.fail(root["contact"], "contact", "contact parameters without walls: add walls or remove contact");
    read_contact(in, root["contact"], c);
  } else if (!c.walls.empty()) {
    in.fail(root["walls"], "contact",
            "walls need the contact parameters: add a contact block (youngs_modulus, poisson_ratio, restitution, "
            "friction)");
  }
  if (const YAML::Node lub = root["lubrication"]) {
    in.only(lub, "lubrication", {"viscosity", "below_gap", "min_gap"});
    if (c.walls.empty())
      in.fail(lub, "lubrication", "lubrication acts between the body and walls: add walls or remove it");
    c.lubrication.viscosity = in.positive(lub["viscosity"], "lubrication.viscosity", "Pa s");
    c.lubrication.below_gap = in.positive(lub["below_gap"], "lubrication.below_gap", "m");
    c.lubrication.min_gap = in.positive(lub["min_gap"], "lubrication.min_gap", "m");
    if (!(c.lubrication.min_gap < c.lubrication.below_gap))
      in.fail(lub["min_gap"], "lubrication.min_gap", "must be smaller than lubrication.below_gap");
  }
  if (const YAML::Node guard = root["guard"]) {
    in.only(guard, "guard", {"max_acceleration", "oscillation_windows"});
    if (guard["max_acceleration"])
      c.guard.max_acceleration = in.positive(guard["max_acceleration"], "guard.max_acceleration", "m/s2");
    if (guard["oscillation_windows"]) {
      const double n = in.at_least_zero(guard["oscillation_windows"], "guard.oscillation_windows");
      if (n != std::floor(n) || n > 1e6)
        in.fail(guard["oscillation_windows"], "guard.oscillation_windows", "expected a whole number (0: off)");
      c.guard.oscillation_windows = static_cast<int>(n);
    }
  }
  fs::path trajectory = "trajectory.csv";
  if (const YAML::Node out = root["output"]) {
    in.only(out, "output", {"trajectory"});
    if (out["trajectory"]) trajectory = in.text(out["trajectory"], "output.trajectory");
  }
  c.trajectory = (trajectory.is_absolute() ? trajectory : folder / trajectory).lexically_normal().string();

  // The initial state must be one the constraint allows and outside every wall.
  RigidState s0 = c.initial_state();
  RigidState projected = s0;
  c.constraint.project_velocities(projected);
  if (c.constraint.type != ConstraintType::prescribed && ((projected.v - s0.v).norm() > 1e-12 * (1 + s0.v.norm()) ||
                                                          (projected.w - s0.w).norm() > 1e-12 * (1 + s0.w.norm())))
    in.fail(root["body"], "body.velocity / body.angular_velocity",
            fmt::format("the initial velocities have components the {} constraint does not allow: give velocities "
                        "it allows (free: any; fixed: none; planar: in the plane, spin about its normal; line: along "
                        "its direction, no spin)",
                        constraint_name(c.constraint.type)));
  if (c.constraint.release_time > 0 && (s0.v.norm() > 0 || s0.w.norm() > 0))
    in.fail(root["constraint"]["release_time"], "constraint.release_time",
            fmt::format("the body is held at rest until t = {:g} s, so it cannot start with body.velocity or "
                        "body.angular_velocity: remove them, or remove release_time",
                        c.constraint.release_time));
  for (std::size_t i = 0; i < c.walls.size(); ++i) {
    const WallProximity p = proximity(c.contact_shape(), s0, c.walls[i]);
    if (p.gap < 0)
      in.fail(root["walls"][i], fmt::format("walls[{}]", i),
              fmt::format("the body intersects wall '{}' at t = 0 (by {:g} m): move body.position or the wall so "
                          "that the body starts on the side its normal points to",
                          c.walls[i].name, -p.gap));
  }
  return c;
}

}  // namespace pfc::rigidbody
