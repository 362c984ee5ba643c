// The case-file loader: what a valid file gives, and that every kind of mistake
// is reported with the file, line, key and the fix (docs/case-file.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/transport/mpi_settings.hpp"
#include "pfc/transport/zmq_settings.hpp"

namespace fs = std::filesystem;

namespace {

using Vars = std::vector<std::pair<std::string, std::string>>;
using pfc::transport::MpiSettings;
using pfc::transport::settings_of;
using pfc::transport::ZmqSettings;
using ::testing::HasSubstr;

// Two participants exchanging one field each way; every test edits a copy.
// Line numbers matter to the tests that check positions (1-based):
//   3 window, 4 end, 6 first participant, 9 its dt, 12 second participant, 15 its dt.
const char* const kValidCase = R"(pfc_case: 1
time:
  window: 1.0e-3
  end: 0.01
participants:
  - name: fluid
    role: fluid
    executable: ./solver
    dt: 1.0e-3
    offers: [forces]
    needs: [state]
  - name: dem
    role: dem
    executable: ./solver
    dt: 1.0e-5
    offers: [state]
    needs: [forces]
)";

// `text` with the one occurrence of `from` replaced by `to`.
std::string replaced(const std::string& text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "'" << from << "' not in the test case";
  EXPECT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' more than once in the test case";
  if (pos == std::string::npos) return text;
  return text.substr(0, pos) + to + text.substr(pos + from.size());
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

void write_program(const fs::path& path) {
  write_file(path, "#!/bin/sh\nexit 0\n");
  fs::permissions(path, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec);
}

class CaseConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "pfc_case_config_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    root_ = pattern;
    dir_ = root_ / "my_case";
    fs::create_directories(dir_);
    write_program(dir_ / "solver");
  }
  void TearDown() override { fs::remove_all(root_); }

  std::string case_path() const { return (dir_ / "case.yaml").string(); }

  pfc::CaseConfig load(const std::string& yaml, const Vars& vars = {}) {
    write_file(case_path(), yaml);
    return pfc::load_case(case_path(), vars);
  }

  // The message of the UserError loading `yaml` must throw.
  std::string error_of(const std::string& yaml, const Vars& vars = {}) {
    write_file(case_path(), yaml);
    try {
      pfc::load_case(case_path(), vars);
    } catch (const pfc::UserError& e) {
      return e.what();
    }
    ADD_FAILURE() << "no UserError for:\n" << yaml;
    return {};
  }

  // "<case file>:<line>:<col>: " for a 1-based position.
  std::string at(int line, int column) const {
    return case_path() + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
  }

  fs::path root_;
  fs::path dir_;
};

// ---------------------------------------------------------------------------
// Valid files

using CaseConfigLoad = CaseConfigTest;

TEST_F(CaseConfigLoad, LoadsTheDummyExchangeCase) {
  // The shipped example, with a stand-in for the pfc-dummy program so the test
  // does not depend on it being built.
  write_program(dir_ / "pfc-dummy");
  const std::string path = std::string(PFC_SOURCE_DIR) + "/cases/dummy_exchange/case.yaml";
  const auto c = pfc::load_case(path, {{"pfc_bin", dir_.string()}});

  EXPECT_EQ(c.path, fs::path(path).lexically_normal().string());
  EXPECT_EQ(c.directory, fs::path(path).parent_path().lexically_normal().string());
  EXPECT_EQ(c.name, "dummy_exchange");
  EXPECT_EQ(c.hash, pfc::hash_file(path));
  EXPECT_DOUBLE_EQ(c.window, 1.0e-3);
  EXPECT_DOUBLE_EQ(c.end_time, 0.1);
  EXPECT_EQ(c.num_windows, 100);
  EXPECT_EQ(c.transport.type, "zmq");
  EXPECT_EQ(settings_of<ZmqSettings>(c.transport).protocol, "ipc");
  EXPECT_DOUBLE_EQ(c.transport.timeout, 20);
  EXPECT_DOUBLE_EQ(c.transport.connect_timeout, 30);
  EXPECT_EQ(c.scheme.type, "serial_staggered");
  EXPECT_EQ(c.scheme.order, (std::vector<std::string>{"dem", "body", "fluid"}));
  EXPECT_TRUE(c.trace.enabled);
  EXPECT_EQ(c.trace.file, c.directory + "/trace.h5");

  ASSERT_EQ(c.participants.size(), 3u);
  const auto& dem = c.participants[1];
  EXPECT_EQ(dem.name, "dem");
  EXPECT_EQ(dem.role, "dem");
  EXPECT_EQ(dem.executable, (dir_ / "pfc-dummy").string());
  EXPECT_EQ(dem.args, (std::vector<std::string>{"--elements", "100000"}));
  EXPECT_EQ(dem.working_directory, c.directory);
  EXPECT_EQ(c.participants[0].substeps, 1);
  EXPECT_EQ(dem.substeps, 100);
  EXPECT_EQ(c.participants[2].substeps, 10);
  EXPECT_EQ(dem.offers, (std::vector<std::string>{"particle_state", "contact_forces"}));
  EXPECT_EQ(dem.needs, (std::vector<std::string>{"particle_forces", "body_kinematics"}));

  // Fields in order of first offer.
  const std::vector<std::pair<std::string, std::string>> expected{{"particle_forces", "fluid"},
                                                                  {"body_traction", "fluid"},
                                                                  {"particle_state", "dem"},
                                                                  {"contact_forces", "dem"},
                                                                  {"body_kinematics", "body"}};
  ASSERT_EQ(c.fields.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(c.fields[i].name, expected[i].first);
    EXPECT_EQ(c.fields[i].id, i);
    EXPECT_EQ(c.fields[i].producer, expected[i].second);
  }
  EXPECT_EQ(c.find_field("body_kinematics")->consumers, (std::vector<std::string>{"fluid", "dem"}));
  EXPECT_EQ(c.find_field("particle_forces")->consumers, (std::vector<std::string>{"dem"}));
}

TEST_F(CaseConfigLoad, AppliesDefaults) {
  const auto c = load(kValidCase);
  EXPECT_EQ(c.path, case_path());
  EXPECT_EQ(c.directory, dir_.string());
  EXPECT_EQ(c.name, "my_case");  // the folder's name
  EXPECT_EQ(c.num_windows, 10);
  EXPECT_EQ(c.transport.type, "zmq");
  ASSERT_NE(c.transport.settings, nullptr) << "the selected transport read its keys (none given: its defaults)";
  const auto& zmq = settings_of<ZmqSettings>(c.transport);
  EXPECT_EQ(zmq.protocol, "ipc");
  EXPECT_EQ(zmq.tcp_host, "127.0.0.1");
  EXPECT_EQ(zmq.tcp_port, 0);
  EXPECT_DOUBLE_EQ(c.transport.timeout, 30);
  EXPECT_DOUBLE_EQ(c.transport.connect_timeout, 60);
  EXPECT_EQ(c.scheme.type, "serial_staggered");
  EXPECT_EQ(c.scheme.order, (std::vector<std::string>{"fluid", "dem"}));  // file order
  EXPECT_FALSE(c.trace.enabled);
  EXPECT_EQ(c.trace.file, (dir_ / "trace.h5").string());
  ASSERT_EQ(c.participants.size(), 2u);
  EXPECT_EQ(c.participants[0].executable, (dir_ / "solver").string());
  EXPECT_EQ(c.participants[0].working_directory, dir_.string());
  EXPECT_TRUE(c.participants[0].args.empty());
  EXPECT_EQ(c.participants[1].substeps, 100);
}

TEST_F(CaseConfigLoad, ReadsEveryOptionalKey) {
  fs::create_directories(dir_ / "run" / "dem");
  const std::string yaml = std::string(kValidCase) + R"(name: other
transport:
  type: mpi
  zmq_protocol: tcp
  tcp_host: node1
  tcp_port: 5555
  timeout: 2.5
  connect_timeout: 7
  mpirun_args: [--oversubscribe, -np, "4"]
scheme:
  type: serial_staggered
  order: [dem, fluid]
trace:
  enabled: yes
  file: run/out.h5
)";
  const auto c = load(replaced(yaml, "    dt: 1.0e-5\n", "    dt: 1.0e-5\n    working_directory: run/dem\n"));
  EXPECT_EQ(c.name, "other");
  EXPECT_EQ(c.transport.type, "mpi");
  EXPECT_DOUBLE_EQ(c.transport.timeout, 2.5);
  EXPECT_DOUBLE_EQ(c.transport.connect_timeout, 7);
  // The selected transport's keys are kept; the others' are checked, not kept.
  EXPECT_EQ(settings_of<MpiSettings>(c.transport).mpirun_args,
            (std::vector<std::string>{"--oversubscribe", "-np", "4"}));
  EXPECT_EQ(c.scheme.order, (std::vector<std::string>{"dem", "fluid"}));
  EXPECT_TRUE(c.trace.enabled);
  EXPECT_EQ(c.trace.file, (dir_ / "run" / "out.h5").string());
  EXPECT_EQ(c.participants[1].working_directory, (dir_ / "run" / "dem").string());
}

TEST_F(CaseConfigLoad, AcceptsRatiosWithinTheTolerance) {
  // 0.3 / 0.1 = 2.9999999999999996 and 0.1 / 0.02 = 5.000000000000001 in binary.
  std::string yaml = replaced(kValidCase, "window: 1.0e-3", "window: 0.1");
  yaml = replaced(yaml, "end: 0.01", "end: 0.3");
  yaml = replaced(yaml, "dt: 1.0e-3", "dt: 0.1");
  yaml = replaced(yaml, "dt: 1.0e-5", "dt: 0.02");
  const auto c = load(yaml);
  EXPECT_EQ(c.num_windows, 3);
  EXPECT_EQ(c.participants[0].substeps, 1);
  EXPECT_EQ(c.participants[1].substeps, 5);
}

TEST_F(CaseConfigLoad, FindsParticipantsAndFields) {
  const auto c = load(kValidCase);
  EXPECT_EQ(c.participant_index("dem"), 1);
  EXPECT_EQ(c.participant_index("nobody"), -1);
  ASSERT_NE(c.find_participant("fluid"), nullptr);
  EXPECT_EQ(c.find_participant("fluid")->role, "fluid");
  EXPECT_EQ(c.find_participant("nobody"), nullptr);
  ASSERT_NE(c.find_field("state"), nullptr);
  EXPECT_EQ(c.find_field("state")->id, 1u);
  EXPECT_EQ(c.find_field("state")->producer, "dem");
  EXPECT_EQ(c.find_field("state")->consumers, (std::vector<std::string>{"fluid"}));
  EXPECT_EQ(c.find_field("nothing"), nullptr);
}

// ---------------------------------------------------------------------------
// The hash the handshake compares

using CaseConfigHash = CaseConfigTest;

TEST_F(CaseConfigHash, IsXxh3OfTheBytesIn16HexDigits) {
  write_file(dir_ / "empty", "");
  write_file(dir_ / "abc", "abc");
  EXPECT_EQ(pfc::hash_file((dir_ / "empty").string()), "2d06800538d394c2");
  EXPECT_EQ(pfc::hash_file((dir_ / "abc").string()), "78af5f94892f3950");
}

TEST_F(CaseConfigHash, CaseHashChangesWithAnyByte) {
  const auto a = load(kValidCase);
  EXPECT_EQ(a.hash, pfc::hash_file(case_path()));
  EXPECT_TRUE(std::regex_match(a.hash, std::regex("[0-9a-f]{16}")));
  const auto b = load(std::string(kValidCase) + "# a comment\n");
  EXPECT_NE(a.hash, b.hash);
}

TEST_F(CaseConfigHash, MissingFileIsAUserError) {
  EXPECT_THROW(pfc::hash_file((dir_ / "absent").string()), pfc::UserError);
}

// ---------------------------------------------------------------------------
// The file itself

using CaseConfigFile = CaseConfigTest;

TEST_F(CaseConfigFile, MissingFileNamesThePath) {
  const std::string path = (dir_ / "nothing.yaml").string();
  try {
    pfc::load_case(path);
    FAIL() << "no error";
  } catch (const pfc::UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ": the case file does not exist; check the path"));
  }
}

TEST_F(CaseConfigFile, FolderInsteadOfFile) {
  try {
    pfc::load_case(dir_.string());
    FAIL() << "no error";
  } catch (const pfc::UserError& e) {
    EXPECT_THAT(e.what(), HasSubstr(dir_.string() + ": is a folder"));
    EXPECT_THAT(e.what(), HasSubstr("case.yaml"));
  }
}

TEST_F(CaseConfigFile, SyntaxErrorNamesFileAndLine) {
  // An unclosed flow list on line 10.
  const auto message = error_of(replaced(kValidCase, "offers: [forces]", "offers: [forces"));
  EXPECT_THAT(message, HasSubstr(case_path() + ":"));
  EXPECT_TRUE(std::regex_search(message, std::regex(": YAML syntax: .+; fix the syntax"))) << message;
  EXPECT_EQ(lines_of(message).size(), 1u) << message;
  // yaml-cpp reports where it noticed the problem: on line 10 or just after it.
  const std::smatch match = [&] {
    std::smatch m;
    std::regex_search(message, m, std::regex(":([0-9]+):[0-9]+: YAML"));
    return m;
  }();
  ASSERT_EQ(match.size(), 2u) << message;
  EXPECT_GE(std::stoi(match[1]), 10) << message;
  EXPECT_LE(std::stoi(match[1]), 12) << message;
}

TEST_F(CaseConfigFile, BadIndentationIsASyntaxError) {
  const auto message = error_of("pfc_case: 1\ntime:\n  window: 1\n end: 2\n");
  EXPECT_THAT(message, HasSubstr(case_path() + ":"));
  EXPECT_THAT(message, HasSubstr("YAML syntax"));
}

TEST_F(CaseConfigFile, EmptyFile) {
  const auto message = error_of("# nothing but a comment\n");
  EXPECT_THAT(message, HasSubstr(at(1, 1) + "(top level): the file is empty; write a case"));
}

TEST_F(CaseConfigFile, TwoDocumentsAreRefused) {
  const auto message = error_of(std::string(kValidCase) + "---\npfc_case: 1\n");
  EXPECT_THAT(message, HasSubstr(at(1, 1) + "(top level): the file holds 2 YAML documents"));
  EXPECT_THAT(message, HasSubstr("remove the '---' separators"));
}

TEST_F(CaseConfigFile, LeadingDocumentMarkerIsOneDocument) { EXPECT_NO_THROW(load("---\n" + std::string(kValidCase))); }

// yaml-cpp 0.7's LoadAll never returned on this input (found by fuzz_case_config).
TEST_F(CaseConfigFile, ScalarWithTrailingCommaEndsAsAUserError) {
  const auto message = error_of("\"a\",");
  EXPECT_THAT(message, HasSubstr(case_path() + ":"));
}

TEST_F(CaseConfigFile, TopLevelNotAMapping) {
  const auto message = error_of("- a\n- b\n");
  EXPECT_THAT(message, HasSubstr(at(1, 1) + "(top level): a list is not a mapping; expected a mapping with keys "
                                            "pfc_case"));
}

// ---------------------------------------------------------------------------
// Keys

using CaseConfigKeys = CaseConfigTest;

TEST_F(CaseConfigKeys, UnknownKeySuggestsTheClosest) {
  const auto message = error_of(replaced(kValidCase, "window: 1.0e-3", "windw: 1.0e-3"));
  EXPECT_THAT(message, HasSubstr(at(3, 3) + "time.windw: unknown key; did you mean 'window'?"));
  // The real key is now missing too, reported at the time section.
  EXPECT_THAT(message, HasSubstr(at(3, 3) + "time.window: missing required key; add the coupling window"));
}

TEST_F(CaseConfigKeys, UnknownParticipantKeySuggestsTheClosest) {
  const auto message = error_of(replaced(kValidCase, "    needs: [state]\n", "    need: [state]\n"));
  EXPECT_THAT(message, HasSubstr(at(11, 5) + "participants[0].need: unknown key; did you mean 'needs'?"));
}

TEST_F(CaseConfigKeys, UnknownKeyFarFromAnyListsTheKnownOnes) {
  const auto message = error_of(std::string(kValidCase) + "colour: blue\n");
  EXPECT_THAT(message, HasSubstr(at(18, 1) + "colour: unknown key; known keys here: pfc_case, name, time, transport, "
                                             "scheme, trace, participants"));
}

TEST_F(CaseConfigKeys, RepeatedKey) {
  const auto message = error_of(replaced(kValidCase, "  end: 0.01\n", "  end: 0.01\n  end: 0.02\n"));
  EXPECT_THAT(message, HasSubstr(at(5, 3) + "time.end: key given twice (first on line 4); keep only one"));
}

TEST_F(CaseConfigKeys, MissingTopLevelKeys) {
  const auto message = error_of("name: x\n");
  EXPECT_THAT(message, HasSubstr(at(1, 1) + "pfc_case: missing required key; add the format version"));
  EXPECT_THAT(message, HasSubstr(at(1, 1) + "time: missing required key; add a time section"));
  EXPECT_THAT(message, HasSubstr(at(1, 1) + "participants: missing required key; add the list of participants"));
  EXPECT_EQ(lines_of(message).size(), 3u) << message;
}

TEST_F(CaseConfigKeys, MissingWindowAndEnd) {
  std::string yaml = replaced(kValidCase, "time:\n  window: 1.0e-3\n  end: 0.01\n", "time: {}\n");
  const auto message = error_of(yaml);
  EXPECT_THAT(message, HasSubstr(at(2, 7) + "time.window: missing required key; add the coupling window length in "
                                            "seconds, e.g. window: 1.0e-3"));
  EXPECT_THAT(message, HasSubstr(at(2, 7) + "time.end: missing required key; add the end time in seconds"));
}

TEST_F(CaseConfigKeys, MissingParticipantKeys) {
  // The second participant has nothing but its offers and needs: all four
  // required keys are reported at once, at the participant.
  const auto message = error_of(replaced(kValidCase,
                                         "  - name: dem\n    role: dem\n    executable: ./solver\n    dt: 1.0e-5\n"
                                         "    offers: [state]\n",
                                         "  - offers: [state]\n"));
  EXPECT_THAT(message, HasSubstr(at(12, 5) + "participants[1].name: missing required key; add the participant's name"));
  EXPECT_THAT(message, HasSubstr(at(12, 5) + "participants[1].role: missing required key; add the participant's role: "
                                             "role: fluid | dem | body"));
  EXPECT_THAT(message,
              HasSubstr(at(12, 5) + "participants[1].executable: missing required key; add the program to run"));
  EXPECT_THAT(message, HasSubstr(at(12, 5) + "participants[1].dt: missing required key; add the participant's time "
                                             "step in seconds"));
}

TEST_F(CaseConfigKeys, KeyWithoutValue) {
  const auto message = error_of(replaced(kValidCase, "dt: 1.0e-5", "dt:"));
  EXPECT_THAT(message, HasSubstr(at(15, 5) + "participants[1].dt: empty is not a number; expected the participant's "
                                             "time step in seconds"));
}

// ---------------------------------------------------------------------------
// Types and values

using CaseConfigValues = CaseConfigTest;

TEST_F(CaseConfigValues, WindowNotANumber) {
  const auto message = error_of(replaced(kValidCase, "window: 1.0e-3", "window: \"abc\""));
  EXPECT_EQ(message, at(3, 11) +
                         "time.window: 'abc' is not a number; expected the coupling window in seconds, > 0, "
                         "e.g. 1.0e-3");
}

TEST_F(CaseConfigValues, NumberWithTrailingText) {
  const auto message = error_of(replaced(kValidCase, "end: 0.01", "end: 0.01s"));
  EXPECT_THAT(message, HasSubstr(at(4, 8) + "time.end: '0.01s' is not a number; expected the end time in seconds"));
}

TEST_F(CaseConfigValues, ArgsNotAList) {
  const auto message = error_of(replaced(kValidCase, "    dt: 1.0e-3\n", "    dt: 1.0e-3\n    args: --verbose\n"));
  EXPECT_THAT(message, HasSubstr(at(10, 11) + "participants[0].args: '--verbose' is not a list; expected a list of "
                                              "arguments, e.g. [--elements, \"100000\"]"));
}

TEST_F(CaseConfigValues, ListElementNotText) {
  const auto message = error_of(replaced(kValidCase, "offers: [forces]", "offers: [forces, [a, b]]"));
  EXPECT_THAT(message, HasSubstr(at(10, 22) + "participants[0].offers[1]: a list is not text; expected text"));
}

TEST_F(CaseConfigValues, TimeoutMustBePositive) {
  const std::string yaml = std::string(kValidCase) + "transport:\n  timeout: -1\n  connect_timeout: 0\n";
  const auto message = error_of(yaml);
  EXPECT_THAT(message, HasSubstr(at(19, 12) + "transport.timeout: -1 is not > 0; expected the longest silence of a "
                                              "participant in seconds, > 0"));
  EXPECT_THAT(message, HasSubstr(at(20, 20) + "transport.connect_timeout: 0 is not > 0; expected"));
}

TEST_F(CaseConfigLoad, TheZmqTransportReadsItsKeys) {
  const auto c =
      load(std::string(kValidCase) + "transport:\n  zmq_protocol: tcp\n  tcp_host: node1\n  tcp_port: 5555\n");
  const auto& zmq = settings_of<ZmqSettings>(c.transport);
  EXPECT_EQ(zmq.protocol, "tcp");
  EXPECT_EQ(zmq.tcp_host, "node1");
  EXPECT_EQ(zmq.tcp_port, 5555);
}

TEST_F(CaseConfigValues, UnknownTransportKeyListsEveryTransportsKeys) {
  const auto message = error_of(std::string(kValidCase) + "transport:\n  hosts: [a, b]\n");
  EXPECT_THAT(message, HasSubstr(at(19, 3) + "transport.hosts: unknown key; known keys here: type, timeout, "
                                             "connect_timeout, zmq_protocol, tcp_host, tcp_port, mpirun_args"));
}

TEST_F(CaseConfigValues, MisspelledKeyOfTheOtherTransportSuggestsIt) {
  const auto message = error_of(std::string(kValidCase) + "transport:\n  type: mpi\n  mpirun_arg: [-v]\n");
  EXPECT_THAT(message, HasSubstr(at(20, 3) + "transport.mpirun_arg: unknown key; did you mean 'mpirun_args'?"));
}

// A transport checks its keys even when another one is selected: switching the
// type must not bring a hidden mistake to light later.
TEST_F(CaseConfigValues, KeysOfATransportNotSelectedAreStillChecked) {
  const auto message = error_of(std::string(kValidCase) + "transport:\n  type: zmq\n  mpirun_args: -v\n");
  EXPECT_THAT(message, HasSubstr(at(20, 16) + "transport.mpirun_args: '-v' is not a list; expected a list of mpirun "
                                              "arguments, e.g. [--oversubscribe]"));
}

TEST_F(CaseConfigValues, DtMustBePositive) {
  const auto message = error_of(replaced(kValidCase, "dt: 1.0e-5", "dt: -1.0e-5"));
  EXPECT_THAT(message, HasSubstr(at(15, 9) + "participants[1].dt: -1.0e-5 is not > 0; expected"));
}

TEST_F(CaseConfigValues, PortOutOfRange) {
  const auto message = error_of(std::string(kValidCase) + "transport:\n  tcp_port: 70000\n");
  EXPECT_THAT(message, HasSubstr(at(19, 13) + "transport.tcp_port: 70000 is out of range [0, 65535]; expected a TCP "
                                              "port"));
}

TEST_F(CaseConfigValues, SectionNotAMapping) {
  const auto message = error_of(std::string(kValidCase) + "trace: yes\n");
  EXPECT_THAT(message,
              HasSubstr(at(18, 8) + "trace: 'yes' is not a mapping; expected a mapping with keys enabled and file"));
}

TEST_F(CaseConfigValues, TraceEnabledNotABoolean) {
  const auto message = error_of(std::string(kValidCase) + "trace:\n  enabled: maybe\n");
  EXPECT_THAT(message, HasSubstr(at(19, 12) + "trace.enabled: 'maybe' is not a boolean; expected true or false"));
}

TEST_F(CaseConfigValues, FormatVersionMustBe1) {
  const auto message = error_of(replaced(kValidCase, "pfc_case: 1", "pfc_case: 2"));
  EXPECT_EQ(message, at(1, 11) +
                         "pfc_case: format version 2 is not supported; this pfc reads version 1: write "
                         "pfc_case: 1 (see docs/case-file.md)");
}

TEST_F(CaseConfigValues, FormatVersionNotAnInteger) {
  const auto message = error_of(replaced(kValidCase, "pfc_case: 1", "pfc_case: 1.5"));
  EXPECT_THAT(message, HasSubstr(at(1, 11) + "pfc_case: '1.5' is not an integer; expected the format version 1"));
}

TEST_F(CaseConfigValues, UnknownRoleSuggestsTheClosest) {
  const auto message = error_of(replaced(kValidCase, "role: dem", "role: DEM_"));
  EXPECT_THAT(message, HasSubstr(at(13, 11) + "participants[1].role: 'DEM_' is not a known role; did you mean 'dem'? "
                                              "expected one of: fluid, dem, body"));
}

TEST_F(CaseConfigValues, UnknownTransport) {
  const auto message = error_of(std::string(kValidCase) + "transport:\n  type: zmqq\n");
  EXPECT_THAT(message, HasSubstr(at(19, 9) + "transport.type: 'zmqq' is not a known transport; did you mean 'zmq'? "
                                             "expected one of: zmq, mpi"));
}

TEST_F(CaseConfigValues, UnknownZmqProtocol) {
  const auto message = error_of(std::string(kValidCase) + "transport:\n  zmq_protocol: udp\n");
  EXPECT_THAT(message, HasSubstr(at(19, 17) + "transport.zmq_protocol: 'udp' is not a known zmq protocol"));
  EXPECT_THAT(message, HasSubstr("expected one of: ipc, tcp"));
}

TEST_F(CaseConfigValues, UnknownScheme) {
  const auto message = error_of(std::string(kValidCase) + "scheme:\n  type: parallel\n");
  EXPECT_THAT(message, HasSubstr(at(19, 9) + "scheme.type: 'parallel' is not a known coupling scheme; expected one "
                                             "of: serial_staggered"));
}

TEST_F(CaseConfigValues, InvalidParticipantName) {
  const auto message = error_of(replaced(kValidCase, "name: dem", "name: my dem"));
  EXPECT_THAT(message, HasSubstr(at(12, 11) + "participants[1].name: 'my dem' is not a valid name; use letters, "
                                              "digits, '_' and '-' only"));
}

// ---------------------------------------------------------------------------
// Time: substeps per window and windows per run

using CaseConfigTime = CaseConfigTest;

TEST_F(CaseConfigTime, DtThatDoesNotDivideTheWindow) {
  const auto message = error_of(replaced(kValidCase, "dt: 1.0e-5", "dt: 3.0e-4"));
  EXPECT_EQ(message, at(15, 9) +
                         "participants[1].dt: dt = 0.0003 s does not divide the window 0.001 s "
                         "(window/dt = 3.33333333333); a participant takes a whole number of steps per window: "
                         "use dt = window/N, e.g. 0.000333333333333 (N=3) or 0.00025 (N=4)");
}

TEST_F(CaseConfigTime, DtLongerThanTheWindow) {
  const auto message = error_of(replaced(kValidCase, "dt: 1.0e-5", "dt: 2.0e-3"));
  EXPECT_THAT(message, HasSubstr(at(15, 9) + "participants[1].dt: dt = 0.002 s is longer than the window 0.001 s "
                                             "(window/dt = 0.5)"));
  EXPECT_THAT(message, HasSubstr("use dt = window/N, e.g. 0.001 (N=1)"));
}

TEST_F(CaseConfigTime, EndThatIsNotAWholeNumberOfWindows) {
  const auto message = error_of(replaced(kValidCase, "end: 0.01", "end: 0.0105"));
  EXPECT_EQ(message, at(4, 8) +
                         "time.end: end = 0.0105 s is not a whole number of windows of 0.001 s "
                         "(end/window = 10.5); a run is a whole number of windows: use end = N * window, "
                         "e.g. 0.01 (N=10) or 0.011 (N=11)");
}

TEST_F(CaseConfigTime, EndShorterThanAWindow) {
  const auto message = error_of(replaced(kValidCase, "end: 0.01", "end: 1.0e-4"));
  EXPECT_THAT(message, HasSubstr(at(4, 8) + "time.end: end = 0.0001 s is shorter than one window of 0.001 s "
                                            "(end/window = 0.1)"));
}

// ---------------------------------------------------------------------------
// Participants and fields

using CaseConfigParticipants = CaseConfigTest;

TEST_F(CaseConfigParticipants, TwoWithTheSameName) {
  const auto message = error_of(replaced(kValidCase, "name: dem", "name: fluid"));
  EXPECT_THAT(message, HasSubstr(at(12, 11) + "participants[1].name: participant name 'fluid' is already used by "
                                              "participants[0]; give every participant a different name"));
}

TEST_F(CaseConfigParticipants, EmptyList) {
  const std::string yaml = std::string("pfc_case: 1\ntime: {window: 1, end: 1}\nparticipants: []\n");
  const auto message = error_of(yaml);
  EXPECT_THAT(message, HasSubstr(at(3, 15) + "participants: the list is empty; add at least one participant"));
}

TEST_F(CaseConfigParticipants, NeededFieldThatNobodyOffers) {
  const auto message = error_of(replaced(kValidCase, "needs: [forces]", "needs: [forcs]"));
  EXPECT_EQ(message, at(17, 13) +
                         "participants[1].needs[0]: participant 'dem' needs field 'forcs' that no "
                         "participant offers; did you mean 'forces'? add it to the offers of the "
                         "participant that computes it (offered fields: forces, state)");
}

TEST_F(CaseConfigParticipants, FieldOfferedTwice) {
  const auto message = error_of(replaced(kValidCase, "offers: [state]", "offers: [state, forces]"));
  EXPECT_THAT(message, HasSubstr(at(16, 21) + "participants[1].offers[1]: field 'forces' is already offered by "
                                              "participant 'fluid' (participants[0].offers[0]); a field has exactly "
                                              "one producer: remove it from one of the two offers lists"));
}

TEST_F(CaseConfigParticipants, FieldNeededByItsOwnProducer) {
  const auto message = error_of(replaced(kValidCase, "needs: [forces]", "needs: [forces, state]"));
  EXPECT_THAT(message, HasSubstr(at(17, 21) + "participants[1].needs[1]: participant 'dem' needs field 'state' that "
                                              "it offers itself; fields go from one participant to others"));
}

TEST_F(CaseConfigParticipants, FieldListedTwice) {
  const auto message = error_of(replaced(kValidCase, "needs: [forces]", "needs: [forces, forces]"));
  EXPECT_THAT(message,
              HasSubstr(at(17, 21) + "participants[1].needs[1]: field 'forces' is listed twice; list it once"));
}

// ---------------------------------------------------------------------------
// scheme.order

using CaseConfigOrder = CaseConfigTest;

TEST_F(CaseConfigOrder, UnknownParticipant) {
  const auto message = error_of(std::string(kValidCase) + "scheme:\n  order: [dem, fluidd]\n");
  EXPECT_THAT(message, HasSubstr(at(19, 16) + "scheme.order[1]: 'fluidd' is not a participant; did you mean 'fluid'? "
                                              "participants: fluid, dem"));
  // And fluid is then missing from the order.
  EXPECT_THAT(message, HasSubstr(at(19, 10) + "scheme.order: participant 'fluid' is missing"));
}

TEST_F(CaseConfigOrder, MissingParticipant) {
  const auto message = error_of(std::string(kValidCase) + "scheme:\n  order: [dem]\n");
  EXPECT_EQ(message, at(19, 10) +
                         "scheme.order: participant 'fluid' is missing; list every participant exactly once, "
                         "e.g. order: [fluid, dem]");
}

TEST_F(CaseConfigOrder, ParticipantTwice) {
  const auto message = error_of(std::string(kValidCase) + "scheme:\n  order: [dem, fluid, dem]\n");
  EXPECT_EQ(message, at(19, 23) + "scheme.order[2]: participant 'dem' is listed twice; list it once");
}

// ---------------------------------------------------------------------------
// ${name} substitution

using CaseConfigSubstitution = CaseConfigTest;

TEST_F(CaseConfigSubstitution, FromVarsThenEnvironment) {
  // In a flow list [..] braces are YAML syntax: values with ${...} are quoted there.
  fs::create_directories(dir_ / "bin");
  write_program(dir_ / "bin" / "tool");
  ::setenv("PFC_TEST_CASE_SUFFIX", "from_env", 1);
  ::setenv("pfc_bin", "/nonexistent", 1);  // vars win over the environment
  std::string yaml = replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5",
                              "executable: ${pfc_bin}/tool\n    dt: 1.0e-5\n"
                              "    args: [\"--name=${PFC_TEST_CASE_SUFFIX}\", $plain, \"${pfc_bin}\"]");
  const auto c = load(yaml, {{"pfc_bin", (dir_ / "bin").string()}});
  ::unsetenv("PFC_TEST_CASE_SUFFIX");
  ::unsetenv("pfc_bin");
  EXPECT_EQ(c.participants[1].executable, (dir_ / "bin" / "tool").string());
  EXPECT_EQ(c.participants[1].args, (std::vector<std::string>{"--name=from_env", "$plain", (dir_ / "bin").string()}));
}

TEST_F(CaseConfigSubstitution, InPaths) {
  fs::create_directories(dir_ / "work");
  std::string yaml = replaced(kValidCase, "    dt: 1.0e-5\n", "    dt: 1.0e-5\n    working_directory: ${where}\n");
  yaml += "trace:\n  enabled: true\n  file: ${where}/t.h5\n";
  const auto c = load(yaml, {{"where", "work"}});
  EXPECT_EQ(c.participants[1].working_directory, (dir_ / "work").string());
  EXPECT_EQ(c.trace.file, (dir_ / "work" / "t.h5").string());
}

TEST_F(CaseConfigSubstitution, UnknownVariableNamesTheKey) {
  std::string yaml =
      replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5", "executable: ${pfc_bn}/solver\n    dt: 1.0e-5");
  const auto message = error_of(yaml, {{"pfc_bin", dir_.string()}});
  EXPECT_EQ(message, at(14, 17) +
                         "participants[1].executable: unknown variable '${pfc_bn}'; did you mean 'pfc_bin'? "
                         "set the environment variable pfc_bn or correct the name (variables given by pfc: "
                         "pfc_bin)");
}

TEST_F(CaseConfigSubstitution, UnknownVariableInArgs) {
  const auto message =
      error_of(replaced(kValidCase, "    dt: 1.0e-3\n", "    dt: 1.0e-3\n    args: [a, \"${nope}\"]\n"));
  EXPECT_THAT(message, HasSubstr(at(10, 15) + "participants[0].args[1]: unknown variable '${nope}'"));
}

TEST_F(CaseConfigSubstitution, UnclosedVariable) {
  const auto message = error_of(replaced(kValidCase, "    dt: 1.0e-3\n", "    dt: 1.0e-3\n    args: [\"${x\"]\n"));
  EXPECT_THAT(message, HasSubstr(at(10, 12) + "participants[0].args[0]: '${' without closing '}' in '${x'; write "
                                              "variables as ${name}"));
}

// ---------------------------------------------------------------------------
// Executables and folders

using CaseConfigPaths = CaseConfigTest;

TEST_F(CaseConfigPaths, BareNameIsLookedUpInPath) {
  const auto c = load(replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5", "executable: sh\n    dt: 1.0e-5"));
  EXPECT_TRUE(fs::path(c.participants[1].executable).is_absolute());
  EXPECT_EQ(fs::path(c.participants[1].executable).filename(), "sh");
}

TEST_F(CaseConfigPaths, BareNameNotInPath) {
  const auto message = error_of(
      replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5", "executable: no-such-solver-xyz\n    dt: 1.0e-5"));
  EXPECT_EQ(message, at(14, 17) +
                         "participants[1].executable: 'no-such-solver-xyz' is not found in PATH; give the "
                         "program's path (relative to the case folder or absolute) or add its folder to PATH");
}

TEST_F(CaseConfigPaths, MissingExecutableShowsTheExpandedPath) {
  std::string yaml =
      replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5", "executable: ${pfc_bin}/pfc-dummy\n    dt: 1.0e-5");
  const auto message = error_of(yaml, {{"pfc_bin", (dir_ / "bin").string()}});
  EXPECT_THAT(message, HasSubstr(at(14, 17) + "participants[1].executable: '${pfc_bin}/pfc-dummy' (= '" +
                                 (dir_ / "bin" / "pfc-dummy").string() +
                                 "') does not exist; build or install the program, or correct the path"));
}

TEST_F(CaseConfigPaths, ExecutableNotExecutable) {
  write_file(dir_ / "data.txt", "not a program");
  const auto message =
      error_of(replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5", "executable: ./data.txt\n    dt: 1.0e-5"));
  EXPECT_THAT(message, HasSubstr(at(14, 17) + "participants[1].executable: './data.txt' (= '" +
                                 (dir_ / "data.txt").string() + "') is not executable; make it executable"));
}

TEST_F(CaseConfigPaths, ExecutableIsAFolder) {
  fs::create_directories(dir_ / "sub");
  const auto message =
      error_of(replaced(kValidCase, "executable: ./solver\n    dt: 1.0e-5", "executable: sub/\n    dt: 1.0e-5"));
  EXPECT_THAT(message, HasSubstr("participants[1].executable: 'sub/' (="));
  EXPECT_THAT(message, HasSubstr("is not a file; give the path of the program itself"));
}

TEST_F(CaseConfigPaths, RelativeToTheCaseFolderNotTheCurrentOne) {
  // Loaded from elsewhere: ./solver still means the solver next to the case file.
  const auto cwd = fs::current_path();
  fs::current_path(root_);
  write_file(case_path(), kValidCase);
  const auto c = pfc::load_case("my_case/case.yaml");
  fs::current_path(cwd);
  EXPECT_EQ(c.path, case_path());
  EXPECT_EQ(c.participants[0].executable, (dir_ / "solver").string());
}

TEST_F(CaseConfigPaths, MissingWorkingDirectory) {
  const auto message =
      error_of(replaced(kValidCase, "    dt: 1.0e-5\n", "    dt: 1.0e-5\n    working_directory: nowhere\n"));
  EXPECT_THAT(message, HasSubstr(at(16, 24) + "participants[1].working_directory: 'nowhere' (= '" +
                                 (dir_ / "nowhere").string() + "') is not an existing folder; create it"));
}

TEST_F(CaseConfigPaths, TraceFolderMustExistWhenEnabled) {
  const std::string yaml = std::string(kValidCase) + "trace:\n  enabled: true\n  file: out/trace.h5\n";
  const auto message = error_of(yaml);
  EXPECT_THAT(message, HasSubstr(at(20, 9) + "trace.file: the folder of 'out/trace.h5' (= '" +
                                 (dir_ / "out" / "trace.h5").string() + "') does not exist; create it"));
  // Not checked when tracing is off: nothing will be written.
  EXPECT_NO_THROW(load(replaced(yaml, "enabled: true", "enabled: false")));
}

// ---------------------------------------------------------------------------
// The report as a whole

using CaseConfigReport = CaseConfigTest;

TEST_F(CaseConfigReport, ListsEveryProblemOnePerLineInFileOrder) {
  std::string yaml = replaced(kValidCase, "pfc_case: 1", "pfc_case: 3");
  yaml = replaced(yaml, "end: 0.01", "end: 0.0105");
  yaml = replaced(yaml, "role: fluid", "role: water");
  yaml = replaced(yaml, "dt: 1.0e-5", "dt: 3.0e-4");
  yaml = replaced(yaml, "needs: [forces]", "needs: [forcs]");
  yaml += "extra: 1\n";
  const auto message = error_of(yaml);
  const auto lines = lines_of(message);
  ASSERT_EQ(lines.size(), 6u) << message;
  const std::vector<std::string> keys{
      "pfc_case", "time.end", "participants[0].role", "participants[1].dt", "participants[1].needs[0]", "extra"};
  // Every line: <file>:<line>:<col>: <key path>: <what>; <fix>, in file order.
  const std::regex form("(.+):([0-9]+):([0-9]+): ([^ ]+): (.+); (.+)");
  int previous_line = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(lines[i], m, form)) << lines[i];
    EXPECT_EQ(m[1], case_path());
    EXPECT_EQ(m[4], keys[i]) << lines[i];
    EXPECT_GE(std::stoi(m[2]), previous_line);
    previous_line = std::stoi(m[2]);
  }
}

}  // namespace

TEST_F(CaseConfigLoad, ReadsSetupCommandsAndEnvironment) {
  const auto c = load(replaced(kValidCase, "    offers: [forces]\n",
                               "    offers: [forces]\n    setup: [blockMesh, \"echo ${HOME}\"]\n"
                               "    env: [\"WM_PROJECT_DIR=/usr/share/openfoam\"]\n"));
  const auto& fluid = c.participants[0];
  ASSERT_EQ(fluid.setup.size(), 2u);
  EXPECT_EQ(fluid.setup[0], "blockMesh");
  EXPECT_EQ(fluid.setup[1], std::string("echo ") + std::getenv("HOME"));
  ASSERT_EQ(fluid.env.size(), 1u);
  EXPECT_EQ(fluid.env[0].first, "WM_PROJECT_DIR");
  EXPECT_EQ(fluid.env[0].second, "/usr/share/openfoam");
}

TEST_F(CaseConfigParticipants, EnvironmentEntryWithoutEqualsSignIsNamed) {
  const auto message =
      error_of(replaced(kValidCase, "    offers: [forces]\n", "    offers: [forces]\n    env: [JUSTANAME]\n"));
  EXPECT_THAT(message,
              HasSubstr("participants[0].env[0]: 'JUSTANAME' is not NAME=value; write each variable as NAME=value"));
}
