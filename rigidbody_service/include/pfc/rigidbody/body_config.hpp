#pragma once
// The input file of pfc-rigidbody (YAML; keys in docs/rigidbody-service.md),
// read and checked in full before the first window: every unknown key, value
// out of range, unreadable or open STL, wrong expression and body that starts
// inside a wall is a pfc::UserError naming the file and key and the fix.
#include <optional>
#include <string>
#include <vector>

#include "pfc/rigidbody/constraint.hpp"
#include "pfc/rigidbody/instability_guard.hpp"
#include "pfc/rigidbody/lubrication.hpp"
#include "pfc/rigidbody/mass_properties.hpp"
#include "pfc/rigidbody/wall_contact.hpp"

namespace pfc::rigidbody {

enum class Shape { sphere, cylinder, box, stl };

struct BodyConfig {
  std::string path;  // the input file
  Shape shape = Shape::sphere;
  double radius = 0, length = 0;
  Vector3d size = Vector3d::Zero();
  std::string stl_file;  // absolute
  MassProperties mass;
  // Initial state, of the shape's own frame (the orientation as given).
  Vector3d position = Vector3d::Zero();
  Quaterniond orientation = Quaterniond::Identity();
  Vector3d velocity = Vector3d::Zero();
  Vector3d angular_velocity = Vector3d::Zero();
  Vector3d gravity = Vector3d::Zero();
  Constraint constraint;
  std::vector<Wall> walls;
  std::optional<ContactLaw> contact;
  Lubrication lubrication;
  GuardSettings guard;
  std::string trajectory;  // absolute path of the CSV

  // The contact shape (sphere or cylinder; only those take walls).
  ContactShape contact_shape() const;
  // The initial state of the principal frame, in world coordinates.
  RigidState initial_state() const;
};

// Reads and checks `path`; relative paths in it are relative to its folder.
BodyConfig load_body_config(const std::string& path);

}  // namespace pfc::rigidbody
