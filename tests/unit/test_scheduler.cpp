// The sync-point scheduler: order of steps and where each input comes from,
// for the serial staggered scheme.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "pfc/core/case_config.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/scheduler/coupling_scheme.hpp"

namespace fs = std::filesystem;
using namespace pfc;

namespace {

// Writes a case (three participants as in cases/dummy_exchange) with the given scheme lines.
CaseConfig load_with_scheme(const std::string& scheme_lines) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-sched-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path exe = dir / "solver";
  std::ofstream(exe) << "#!/bin/sh\n";
  fs::permissions(exe, fs::perms::owner_all);
  std::ofstream(dir / "case.yaml")
      << "pfc_case: 1\ntime:\n  window: 1.0e-3\n  end: 1.0e-2\n"
      << scheme_lines
      << "participants:\n"
         "  - {name: fluid, role: fluid, executable: ./solver, dt: 1.0e-3,\n"
         "     offers: [particle_forces, body_traction], needs: [particle_state, body_kinematics]}\n"
         "  - {name: dem, role: dem, executable: ./solver, dt: 1.0e-5,\n"
         "     offers: [particle_state, contact_forces], needs: [particle_forces, body_kinematics]}\n"
         "  - {name: body, role: body, executable: ./solver, dt: 1.0e-4,\n"
         "     offers: [body_kinematics], needs: [body_traction, contact_forces]}\n";
  return load_case((dir / "case.yaml").string());
}

std::int64_t source_window(const CaseConfig& c, const scheduler::Step& step, const std::string& field) {
  for (const auto& in : step.inputs)
    if (c.fields.at(in.field).name == field) return in.produced_in;
  ADD_FAILURE() << "step has no input " << field;
  return -99;
}

std::vector<std::string> order_of(const CaseConfig& c, const scheduler::SyncPoint& sp) {
  std::vector<std::string> names;
  for (const auto& s : sp.steps) names.push_back(c.participants.at(s.participant).name);
  return names;
}

}  // namespace

TEST(Scheduler, SerialStaggeredRunsParticipantsInTheGivenOrder) {
  const auto c = load_with_scheme("scheme:\n  type: serial_staggered\n  order: [dem, body, fluid]\n");
  const auto scheme = scheduler::make_coupling_scheme(c);
  EXPECT_EQ(scheme->name(), "serial_staggered");
  const auto sp = scheme->sync_point(3);
  EXPECT_EQ(sp.index, 3u);
  EXPECT_DOUBLE_EQ(sp.time, 3e-3);
  EXPECT_EQ(order_of(c, sp), (std::vector<std::string>{"dem", "body", "fluid"}));
}

TEST(Scheduler, InputsComeFromEarlierStepsOfThisWindowOrFromThePreviousWindow) {
  const auto c = load_with_scheme("scheme:\n  type: serial_staggered\n  order: [dem, body, fluid]\n");
  const auto scheme = scheduler::make_coupling_scheme(c);
  const auto sp0 = scheme->sync_point(0);
  // dem runs first: in window 0 nothing exists yet.
  EXPECT_EQ(source_window(c, sp0.steps[0], "particle_forces"), -1);
  EXPECT_EQ(source_window(c, sp0.steps[0], "body_kinematics"), -1);
  // body after dem: contact forces of this window, traction (fluid runs last) not yet.
  EXPECT_EQ(source_window(c, sp0.steps[1], "contact_forces"), 0);
  EXPECT_EQ(source_window(c, sp0.steps[1], "body_traction"), -1);
  // fluid last: everything from this window.
  EXPECT_EQ(source_window(c, sp0.steps[2], "particle_state"), 0);
  EXPECT_EQ(source_window(c, sp0.steps[2], "body_kinematics"), 0);
  const auto sp7 = scheme->sync_point(7);
  EXPECT_EQ(source_window(c, sp7.steps[0], "particle_forces"), 6);
  EXPECT_EQ(source_window(c, sp7.steps[1], "body_traction"), 6);
  EXPECT_EQ(source_window(c, sp7.steps[1], "contact_forces"), 7);
}

TEST(Scheduler, OutputsGoToEveryConsumer) {
  const auto c = load_with_scheme("scheme:\n  order: [fluid, dem, body]\n");
  const auto sp = scheduler::make_coupling_scheme(c)->sync_point(0);
  const auto& body = sp.steps[2];
  ASSERT_EQ(body.outputs.size(), 1u);
  EXPECT_EQ(c.fields.at(body.outputs[0].field).name, "body_kinematics");
  std::vector<std::string> to;
  for (int p : body.outputs[0].to) to.push_back(c.participants.at(p).name);
  EXPECT_EQ(to, (std::vector<std::string>{"fluid", "dem"}));
  // fluid first here: it starts every window from the previous window's particles.
  EXPECT_EQ(source_window(c, sp.steps[0], "particle_state"), -1);
}

TEST(Scheduler, DefaultOrderIsTheFileOrder) {
  const auto c = load_with_scheme("");
  const auto sp = scheduler::make_coupling_scheme(c)->sync_point(0);
  EXPECT_EQ(order_of(c, sp), (std::vector<std::string>{"fluid", "dem", "body"}));
}

TEST(Scheduler, DescribeNamesStepsReadsAndSends) {
  const auto c = load_with_scheme("scheme:\n  order: [dem, body, fluid]\n");
  const auto text = scheduler::describe(c, {scheduler::make_coupling_scheme(c)->sync_point(0)});
  EXPECT_NE(text.find("1. dem (dem) advances 100 steps of 1e-05 s"), std::string::npos) << text;
  EXPECT_NE(text.find("reads  particle_forces    none yet"), std::string::npos) << text;
  EXPECT_NE(text.find("sends  body_kinematics    -> fluid, dem"), std::string::npos) << text;
}

// The case-file loader (core, below the scheduler) keeps its own list of the
// schemes for validation: it must name exactly the registry's schemes.
TEST(CouplingSchemeRegistry, TheCaseFileAcceptsExactlyTheRegisteredSchemes) {
  const auto names = scheduler::coupling_scheme_names();
  ASSERT_FALSE(names.empty());
  std::string listed;
  for (const auto& name : names) {
    listed += (listed.empty() ? "" : ", ") + name;
    const auto c = load_with_scheme("scheme:\n  type: " + name + "\n");
    EXPECT_EQ(scheduler::make_coupling_scheme(c)->name(), name);
  }
  try {
    load_with_scheme("scheme:\n  type: no_such_scheme\n");
    FAIL() << "an unknown scheme was accepted";
  } catch (const UserError& e) {
    const std::string message = e.what();
    const std::string expected = "expected one of: " + listed;
    const auto pos = message.find(expected);
    ASSERT_NE(pos, std::string::npos) << message;
    const auto end = pos + expected.size();
    EXPECT_TRUE(end == message.size() || message[end] == '\n') << "the loader lists more schemes: " << message;
  }
}
