#pragma once
// What a case's scene holds and what it leaves out (issue: skip what a scene
// does not need). Derived from the case file alone: the participants' roles
// and the fields they exchange. `pfc run` prints it before the first window
// and in its summary, so a user sees that, e.g., a case without a body starts
// no rigid-body process and exchanges no body field.
#include <string>
#include <vector>

#include "pfc/core/case_config.hpp"

namespace pfc::coupler {

struct SceneDescription {
  std::vector<std::string> present;   // e.g. "particles (dem)", "a moving body (body)"
  std::vector<std::string> left_out;  // e.g. "no body: no rigid-body process, no body fields, static fluid mesh"
};

SceneDescription describe_scene(const CaseConfig& config);

// One line: "scene: particles (dem), fluid (fluid); left out: no body: ...".
std::string scene_line(const SceneDescription& scene);

}  // namespace pfc::coupler
