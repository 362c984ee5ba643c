// pfc-replay: a participant played from the trace of a recorded run. A run of
// two pfc-dummy participants is recorded; then the fluid is replaced by
// pfc-replay playing the recording, and the other dummy must get, and send,
// exactly what it got and sent in the recorded run (bitwise).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include "pfc/protocol/header.hpp"
#include "pfc/trace/trace_reader.hpp"

namespace fs = std::filesystem;
using pfc::protocol::MessageKind;

namespace {

constexpr int kWindows = 20;

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Two participants as in the fluidized bed (dem first, fluid answers), each a
// pfc-dummy unless `fluid_executable`/`fluid_args` say otherwise; trace on.
fs::path write_case(const std::string& name, int windows, const std::string& fluid_executable,
                    const std::string& fluid_args, const std::string& dem_elements = "1000") {
  const fs::path dir = fs::temp_directory_path() / ("pfc-it-replay-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream out(dir / "case.yaml");
  out << "pfc_case: 1\nname: " << name << "\ntime:\n  window: 1.0e-3\n  end: " << windows << "e-3\n"
      << "transport:\n  type: zmq\n  timeout: 20\n  connect_timeout: 30\n"
      << "scheme:\n  type: serial_staggered\n  order: [dem, fluid]\n"
      << "trace:\n  enabled: true\n  file: trace.h5\n"
      << "participants:\n"
      << "  - name: fluid\n    role: fluid\n    executable: " << fluid_executable << "\n    args: " << fluid_args
      << "\n    dt: 1.0e-3\n    offers: [particle_forces]\n    needs: [particle_state]\n"
      << "  - name: dem\n    role: dem\n    executable: " << PFC_BIN_DIR << "/pfc-dummy\n"
      << "    args: [--elements, \"" << dem_elements << "\"]\n"
      << "    dt: 1.0e-5\n    offers: [particle_state]\n    needs: [particle_forces]\n";
  return dir;
}

struct RunResult {
  int exit_code = -1;
  std::string output;
};

RunResult run_pfc(const fs::path& dir) {
  const std::string cmd = std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                          (dir / "pfc.out").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_text(dir / "pfc.out")};
}

std::string dummy(const std::string& elements = "1000") { return "[--elements, \"" + elements + "\"]"; }

// The data messages of a trace: (field, window) -> payload.
std::map<std::pair<std::string, std::uint64_t>, std::vector<std::byte>> data_of(const fs::path& trace_file) {
  pfc::trace::TraceReader trace(trace_file.string());
  std::map<std::pair<std::string, std::uint64_t>, std::vector<std::byte>> out;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto& h = trace.header(i);
    if (h.kind == MessageKind::data) out[{trace.metadata().fields.at(h.field), h.sync_point}] = trace.payload(i);
  }
  return out;
}

}  // namespace

TEST(Replay, PlaysARecordedParticipantBitwiseAndFindsTheOthersUnchanged) {
  const fs::path recorded = write_case("recorded", kWindows, std::string(PFC_BIN_DIR) + "/pfc-dummy", dummy());
  const RunResult first = run_pfc(recorded);
  ASSERT_EQ(first.exit_code, 0) << first.output;

  const std::string trace = (recorded / "trace.h5").string();
  const fs::path replayed = write_case("replayed", kWindows, std::string(PFC_BIN_DIR) + "/pfc-replay",
                                       "[--trace, " + trace + ", --comparison, comparison.csv, --require-identical]");
  const RunResult second = run_pfc(replayed);
  ASSERT_EQ(second.exit_code, 0) << second.output;

  // The dem dummy checked every particle_forces bitwise against what the recorded fluid sent.
  const std::string dem_log = read_text(replayed / "run" / "logs" / "dem.log");
  EXPECT_NE(dem_log.find("pfc-dummy 'dem': " + std::to_string(kWindows) + " windows, " + std::to_string(kWindows - 1) +
                         " arrays checked, 0 mismatches"),
            std::string::npos)
      << dem_log;
  // The replay found every particle_state equal to the recorded one.
  const std::string replay_log = read_text(replayed / "run" / "logs" / "fluid.log");
  EXPECT_NE(replay_log.find(std::to_string(kWindows) + " windows played, " + std::to_string(kWindows) +
                            " data messages sent"),
            std::string::npos)
      << replay_log;
  EXPECT_NE(replay_log.find("particle_state: " + std::to_string(kWindows) + " arrays compared with the trace, " +
                            std::to_string(kWindows) + " bitwise equal, largest |difference| 0"),
            std::string::npos)
      << replay_log;
  // One row per array received, all bitwise equal (window,field,elements,bitwise_equal,...).
  std::ifstream csv(replayed / "comparison.csv");
  std::string row;
  std::getline(csv, row);
  EXPECT_EQ(row, "window,field,elements,bitwise_equal,max_abs_difference,worst_element");
  int rows = 0;
  while (std::getline(csv, row)) {
    EXPECT_EQ(row, std::to_string(rows) + ",particle_state,1000,1,0,0");
    ++rows;
  }
  EXPECT_EQ(rows, kWindows);

  // The new trace holds exactly the data of the recorded one.
  const auto a = data_of(recorded / "trace.h5");
  const auto b = data_of(replayed / "trace.h5");
  ASSERT_EQ(a.size(), 2u * kWindows);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [key, payload] : a) {
    ASSERT_TRUE(b.count(key)) << key.first << " window " << key.second;
    EXPECT_TRUE(payload == b.at(key)) << key.first << " window " << key.second << " differs";
  }
  fs::remove_all(recorded);
  fs::remove_all(replayed);
}

TEST(Replay, StopsAtTheFirstDifferenceWithRequireIdentical) {
  const fs::path recorded = write_case("recorded-d", 5, std::string(PFC_BIN_DIR) + "/pfc-dummy", dummy());
  ASSERT_EQ(run_pfc(recorded).exit_code, 0);
  // The dem now sends 500 values per array instead of the recorded 1000.
  const fs::path replayed =
      write_case("replayed-d", 5, std::string(PFC_BIN_DIR) + "/pfc-replay",
                 "[--trace, " + (recorded / "trace.h5").string() + ", --require-identical]", "500");
  const RunResult r = run_pfc(replayed);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'fluid' reported an error"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle_state of window 0 is f64 of 500 elements, the trace recorded f64 of 1000 elements"),
            std::string::npos)
      << r.output;
  fs::remove_all(recorded);
  fs::remove_all(replayed);
}

TEST(Replay, RefusesACaseLongerThanTheRecording) {
  const fs::path recorded = write_case("recorded-s", 5, std::string(PFC_BIN_DIR) + "/pfc-dummy", dummy());
  ASSERT_EQ(run_pfc(recorded).exit_code, 0);
  const fs::path replayed = write_case("replayed-s", 8, std::string(PFC_BIN_DIR) + "/pfc-replay",
                                       "[--trace, " + (recorded / "trace.h5").string() + "]");
  const RunResult r = run_pfc(replayed);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("runs 8 windows, but the trace " + (recorded / "trace.h5").string() +
                          " holds 5 complete windows of participant 'fluid': set time.end to at most 0.005"),
            std::string::npos)
      << r.output;
  fs::remove_all(recorded);
  fs::remove_all(replayed);
}
