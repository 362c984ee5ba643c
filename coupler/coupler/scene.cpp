#include "pfc/coupler/scene.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>

#include "pfc/protocol/fields.hpp"

namespace pfc::coupler {
namespace {

namespace fields = protocol::fields;

const ParticipantConfig* with_role(const CaseConfig& config, const std::string& role) {
  for (const auto& p : config.participants)
    if (p.role == role) return &p;
  return nullptr;
}

bool exchanged(const CaseConfig& config, const std::string& field) {
  return std::any_of(config.fields.begin(), config.fields.end(),
                     [&](const FieldConfig& f) { return f.name == field && !f.consumers.empty(); });
}

bool offered(const CaseConfig& config, const std::string& field) {
  return std::any_of(config.fields.begin(), config.fields.end(), [&](const FieldConfig& f) { return f.name == field; });
}

}  // namespace

SceneDescription describe_scene(const CaseConfig& config) {
  SceneDescription scene;
  const auto* fluid = with_role(config, "fluid");
  const auto* dem = with_role(config, "dem");
  const auto* body = with_role(config, "body");
  if (fluid) scene.present.push_back(fmt::format("fluid ({})", fluid->name));
  if (dem) scene.present.push_back(fmt::format("particles ({})", dem->name));

  const bool body_forces_offered =
      offered(config, fields::BodyTraction::name) || offered(config, fields::ContactForces::name);
  const FieldConfig* kinematics = config.find_field(fields::BodyKinematics::name);
  if (!body && kinematics) {
    // Another participant integrates the body (pfc-liggghts --body-dynamics,
    // sub-cycled with its DEM steps).
    scene.present.push_back(fmt::format("a moving body (integrated by {})", kinematics->producer));
    scene.left_out.push_back(fmt::format("no rigid-body process: {} integrates the body", kinematics->producer));
  } else if (!body && !body_forces_offered) {
    scene.left_out.push_back("no body: no rigid-body process, no body fields, static fluid mesh");
  } else if (!body) {
    // The fluid or the DEM holds a body that nothing moves: its forces are
    // reported, and no process integrates its motion.
    scene.present.push_back("a fixed body");
    scene.left_out.push_back("fixed body: no rigid-body process, no body kinematics, no mesh motion");
  } else if (!fluid && !dem) {
    scene.present.push_back(fmt::format("a body alone ({})", body->name));
  } else if (!exchanged(config, fields::BodyKinematics::name)) {
    // The body's pose reaches nobody: it does not move in the fluid or among
    // the particles, so nothing moves a mesh.
    scene.present.push_back(fmt::format("a fixed body ({})", body->name));
    scene.left_out.push_back("fixed body: no body kinematics exchanged, no mesh motion");
  } else {
    scene.present.push_back(fmt::format("a moving body ({})", body->name));
  }
  if (!dem) scene.left_out.push_back("no particles: no DEM process, no particle fields");
  if (!fluid) scene.left_out.push_back("no fluid: no CFD process, no fluid forces");
  return scene;
}

std::string scene_line(const SceneDescription& scene) {
  std::string line = "scene: " + (scene.present.empty() ? std::string("(nothing)")
                                                        : fmt::format("{}", fmt::join(scene.present, ", ")));
  if (!scene.left_out.empty()) line += fmt::format("; left out: {}", fmt::join(scene.left_out, "; "));
  return line;
}

}  // namespace pfc::coupler
