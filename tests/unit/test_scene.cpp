// What `pfc run` says a case's scene holds and leaves out, from the case file
// alone (pfc/coupler/scene.hpp): no body, a fixed body, a moving body, no
// particles.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "pfc/core/case_config.hpp"
#include "pfc/coupler/scene.hpp"

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

struct Entry {
  const char* name;
  const char* role;
  const char* offers;
  const char* needs;
};

// A case file with these participants (each runs /bin/true), loaded.
pfc::CaseConfig load_with(std::initializer_list<Entry> entries) {
  std::string text = "pfc_case: 1\ntime:\n  window: 1.0e-3\n  end: 0.01\nparticipants:\n";
  for (const auto& e : entries)
    text += std::string("  - name: ") + e.name + "\n    role: " + e.role +
            "\n    executable: /bin/true\n    dt: 1.0e-3\n    offers: [" + e.offers + "]\n    needs: [" + e.needs +
            "]\n";
  const fs::path dir = fs::temp_directory_path() / ("pfc_scene_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path file = dir / "case.yaml";
  std::ofstream(file) << text;
  auto config = pfc::load_case(file.string());
  fs::remove_all(dir);
  return config;
}

std::string line_of(const pfc::CaseConfig& config) {
  return pfc::coupler::scene_line(pfc::coupler::describe_scene(config));
}

}  // namespace

TEST(Scene, ParticlesAndFluidWithoutBodyLeaveOutTheRigidBodyProcess) {
  const auto line = line_of(load_with(
      {{"fluid", "fluid", "particle_forces", "particle_state"}, {"dem", "dem", "particle_state", "particle_forces"}}));
  EXPECT_THAT(line, HasSubstr("fluid (fluid), particles (dem)"));
  EXPECT_THAT(line, HasSubstr("no body: no rigid-body process, no body fields, static fluid mesh"));
  EXPECT_THAT(line, Not(HasSubstr("no particles")));
}

TEST(Scene, MovingBodyInFluidLeavesOutTheParticles) {
  const auto line = line_of(load_with(
      {{"body", "body", "body_kinematics", "body_traction"}, {"fluid", "fluid", "body_traction", "body_kinematics"}}));
  EXPECT_THAT(line, HasSubstr("a moving body (body)"));
  EXPECT_THAT(line, HasSubstr("no particles: no DEM process"));
  EXPECT_THAT(line, Not(HasSubstr("no body")));
}

TEST(Scene, BodyWhosePoseNobodyNeedsIsFixed) {
  const auto line = line_of(
      load_with({{"body", "body", "body_kinematics", "body_traction"}, {"fluid", "fluid", "body_traction", ""}}));
  EXPECT_THAT(line, HasSubstr("a fixed body (body)"));
  EXPECT_THAT(line, HasSubstr("no body kinematics exchanged, no mesh motion"));
}

TEST(Scene, FluidHoldingABodyWithoutRigidBodyProcessIsFixed) {
  const auto line = line_of(load_with({{"fluid", "fluid", "particle_forces, body_traction", "particle_state"},
                                       {"dem", "dem", "particle_state", "particle_forces"}}));
  EXPECT_THAT(line, HasSubstr("a fixed body"));
  EXPECT_THAT(line, HasSubstr("fixed body: no rigid-body process, no body kinematics, no mesh motion"));
}

TEST(Scene, BodyAloneLeavesOutFluidAndParticles) {
  const auto line = line_of(load_with({{"body", "body", "body_kinematics", ""}}));
  EXPECT_THAT(line, HasSubstr("a body alone (body)"));
  EXPECT_THAT(line, HasSubstr("no particles"));
  EXPECT_THAT(line, HasSubstr("no fluid: no CFD process"));
}

TEST(Scene, BodyIntegratedByTheDemIsAMovingBodyWithoutRigidBodyProcess) {
  const auto line =
      line_of(load_with({{"dem", "dem", "particle_state, body_kinematics", "particle_forces, body_traction"},
                         {"fluid", "fluid", "particle_forces, body_traction", "particle_state, body_kinematics"}}));
  EXPECT_THAT(line, HasSubstr("a moving body (integrated by dem)"));
  EXPECT_THAT(line, HasSubstr("no rigid-body process: dem integrates the body"));
  EXPECT_THAT(line, Not(HasSubstr("fixed body")));
}
