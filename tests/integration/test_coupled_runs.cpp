// End to end: `pfc run` with the real coupler, a real transport (ZeroMQ ipc/tcp
// or one MPMD mpirun job) and three test participants that exchange known arrays.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../../test_participants/dummy_data.hpp"
#include "pfc/protocol/header.hpp"
#include "pfc/trace/trace_reader.hpp"

namespace fs = std::filesystem;
using pfc::protocol::MessageKind;

namespace {

struct CaseOptions {
  std::string transport = "zmq";
  std::string zmq_protocol = "ipc";
  int windows = 100;
  std::uint64_t elements = 100000;
  double timeout = 20;
  double connect_timeout = 30;
  std::map<std::string, std::string> extra_args;  // participant -> extra dummy arguments
  std::map<std::string, std::string> executable;  // participant -> replacement executable
};

struct RunResult {
  int exit_code = -1;
  std::string output;  // stdout + stderr
  double seconds = 0;
  fs::path dir;
};

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Writes a case with the three dummies (as cases/dummy_exchange) into a fresh folder.
fs::path write_case(const std::string& name, const CaseOptions& o) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-it-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  auto participant = [&](const std::string& p, const std::string& dt, const std::string& offers,
                         const std::string& needs) {
    const auto exe = o.executable.count(p) ? o.executable.at(p) : std::string(PFC_BIN_DIR) + "/pfc-dummy";
    std::string args = "[--elements, \"" + std::to_string(o.elements) + "\"";
    if (o.extra_args.count(p)) args += ", " + o.extra_args.at(p);
    args += "]";
    return "  - name: " + p + "\n    role: " + p + "\n    executable: " + exe + "\n    args: " + args +
           "\n    dt: " + dt + "\n    offers: " + offers + "\n    needs: " + needs + "\n";
  };
  std::ofstream out(dir / "case.yaml");
  out << "pfc_case: 1\nname: " << name << "\ntime:\n  window: 1.0e-3\n  end: " << o.windows << "e-3\n"
      << "transport:\n  type: " << o.transport << "\n  zmq_protocol: " << o.zmq_protocol << "\n  timeout: " << o.timeout
      << "\n  connect_timeout: " << o.connect_timeout << "\n"
      << "scheme:\n  type: serial_staggered\n  order: [dem, body, fluid]\n"
      << "trace:\n  enabled: true\n  file: trace.h5\n"
      << "participants:\n"
      << participant("fluid", "1.0e-3", "[particle_forces, body_traction]", "[particle_state, body_kinematics]")
      << participant("dem", "1.0e-5", "[particle_state, contact_forces]", "[particle_forces, body_kinematics]")
      << participant("body", "1.0e-4", "[body_kinematics]", "[body_traction, contact_forces]");
  return dir;
}

RunResult run_pfc(const fs::path& dir) {
  RunResult r;
  r.dir = dir;
  const std::string cmd = std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + (dir / "case.yaml").string() + " > " +
                          (dir / "pfc.out").string() + " 2>&1";
  const auto t0 = std::chrono::steady_clock::now();
  const int status = std::system(cmd.c_str());
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = read_file(dir / "pfc.out");
  return r;
}

const std::map<std::string, std::vector<std::string>> kNeeds{{"fluid", {"particle_state", "body_kinematics"}},
                                                             {"dem", {"particle_forces", "body_kinematics"}},
                                                             {"body", {"body_traction", "contact_forces"}}};

// Every data message of the trace holds exactly the known array of its field and window.
void expect_trace_holds_what_was_sent(const fs::path& trace_file, std::uint64_t windows, std::uint64_t elements) {
  pfc::trace::TraceReader trace(trace_file.string());
  const auto& fields = trace.metadata().fields;
  ASSERT_EQ(fields.size(), 5u);
  std::map<MessageKind, std::uint64_t> kinds;
  std::map<std::pair<std::string, std::uint64_t>, int> data_seen;
  std::vector<double> expected(elements);
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto& h = trace.header(i);
    ++kinds[h.kind];
    if (h.kind != MessageKind::data) continue;
    const std::string& field = fields.at(h.field);
    ++data_seen[{field, h.sync_point}];
    const auto payload = trace.payload(i);
    ASSERT_EQ(payload.size(), elements * sizeof(double)) << field << " window " << h.sync_point;
    pfc::dummy::fill(field, h.sync_point, expected);
    ASSERT_EQ(std::memcmp(payload.data(), expected.data(), payload.size()), 0)
        << "trace payload of " << field << " window " << h.sync_point << " differs from what was sent";
  }
  EXPECT_EQ(kinds[MessageKind::data], windows * 5);
  EXPECT_EQ(data_seen.size(), windows * 5) << "each field once per window";
  EXPECT_EQ(kinds[MessageKind::hello], 3u);
  EXPECT_EQ(kinds[MessageKind::welcome], 3u);
  // Data goes straight from producer to consumers, and a step starts when its data
  // is in; only a step that receives nothing from the others before it gets an
  // advance from the coupler: dem (first of the order) in window 0.
  EXPECT_EQ(kinds[MessageKind::advance], 1u);
  EXPECT_EQ(kinds[MessageKind::ack], windows * 3);
  EXPECT_EQ(kinds[MessageKind::bye], 6u);  // three from the coupler, three answers
}

// Each dummy checked every array it received bitwise; window 0 lacks the fields
// produced later in the window (serial staggered order dem, body, fluid).
void expect_dummies_checked_everything(const fs::path& dir, std::uint64_t windows) {
  const std::map<std::string, std::uint64_t> not_yet{{"dem", 2}, {"body", 1}, {"fluid", 0}};
  for (const auto& [name, needs] : kNeeds) {
    const std::string log = read_file(dir / "run" / "logs" / (name + ".log"));
    const std::uint64_t checked = windows * needs.size() - not_yet.at(name);
    const std::string line = "pfc-dummy '" + name + "': " + std::to_string(windows) + " windows, " +
                             std::to_string(checked) + " arrays checked, 0 mismatches";
    EXPECT_NE(log.find(line), std::string::npos) << "log of " << name << ":\n" << log;
  }
}

}  // namespace

TEST(CoupledRun, ZeroMqIpcExchangesEveryValueBitwiseFor100Windows) {
  const auto dir = write_case("zmq-ipc", {});
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("finished: 100 windows"), std::string::npos) << r.output;
  expect_dummies_checked_everything(dir, 100);
  expect_trace_holds_what_was_sent(dir / "trace.h5", 100, 100000);
}

TEST(CoupledRun, ZeroMqTcpOnLoopbackWorks) {
  CaseOptions o;
  o.zmq_protocol = "tcp";
  o.windows = 20;
  o.elements = 1000;
  const auto dir = write_case("zmq-tcp", o);
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_dummies_checked_everything(dir, 20);
  expect_trace_holds_what_was_sent(dir / "trace.h5", 20, 1000);
}

TEST(CoupledRun, MpiMpmdJobExchangesEveryValueBitwiseFor100Windows) {
  CaseOptions o;
  o.transport = "mpi";
  const auto dir = write_case("mpi", o);
  const auto r = run_pfc(dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  expect_dummies_checked_everything(dir, 100);
  expect_trace_holds_what_was_sent(dir / "trace.h5", 100, 100000);
}

// Large arrays take the other framing paths: chunks with a checksum trailer,
// over MPI 4 MiB chunks to the peers and 1 MiB ones to the coupler's trace
// copy, and the receiver's hash on its HashWorker thread (from 4 MiB). 1.3e6
// doubles (10.4 MB) make two whole peer chunks and a partial one.
TEST(CoupledRun, LargeArraysArriveBitwiseOverZeroMqAndMpi) {
  for (const std::string transport : {"zmq", "mpi"}) {
    CaseOptions o;
    o.transport = transport;
    o.windows = 4;
    o.elements = 1300000;
    const auto dir = write_case("large-" + transport, o);
    const auto r = run_pfc(dir);
    ASSERT_EQ(r.exit_code, 0) << transport << ":\n" << r.output;
    expect_dummies_checked_everything(dir, 4);
    expect_trace_holds_what_was_sent(dir / "trace.h5", 4, 1300000);
  }
}

// After a participant died: the trace opens, and every window that all three
// participants acknowledged (windows 0 .. n-1) holds its 5 data messages, the
// guarantee protocols/README.md gives. n must lie in [at_least, at_most].
void expect_acknowledged_windows_complete(const fs::path& trace_file, std::uint64_t at_least, std::uint64_t at_most) {
  pfc::trace::TraceReader trace(trace_file.string());
  std::map<std::uint64_t, int> acks, data;
  for (std::size_t i = 0; i < trace.size(); ++i) {
    const auto h = trace.header(i);
    if (h.kind == MessageKind::ack) ++acks[h.sync_point];
    if (h.kind == MessageKind::data) ++data[h.sync_point];
  }
  std::uint64_t acknowledged = 0;
  while (acks[acknowledged] == 3) ++acknowledged;
  EXPECT_GE(acknowledged, at_least);
  EXPECT_LE(acknowledged, at_most);
  for (std::uint64_t w = 0; w < acknowledged; ++w) EXPECT_EQ(data[w], 5) << "window " << w;
}

TEST(CoupledRunFaults, KilledParticipantEndsTheRunNamingItWithAReadableTrace) {
  CaseOptions o;
  o.timeout = 5;
  o.elements = 1000;
  o.extra_args["dem"] = "--die-at-window, \"50\"";
  const auto dir = write_case("killed", o);
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, o.timeout + 10) << "the run must end within the timeout";
  EXPECT_NE(r.output.find("participant 'dem'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("killed by signal 9"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("at sync point 50"), std::string::npos) << r.output;
  // The trace is readable, and every window that all three acknowledged holds
  // its 5 data messages. Acks go in batches (at most one per ms while a
  // participant is busy): dem may die holding the acks of its last windows.
  expect_acknowledged_windows_complete(dir / "trace.h5", 40, 50);
}

// body stops answering at window 10 (no heartbeat), with a 2 s silence timeout.
RunResult run_with_a_participant_that_goes_silent(const std::string& transport) {
  CaseOptions o;
  o.transport = transport;
  o.timeout = 2;
  o.windows = 20;
  o.elements = 100;
  o.extra_args["body"] = "--hang-at-window, \"10\"";
  return run_pfc(write_case("hang-" + transport, o));
}

TEST(CoupledRunFaults, SilentParticipantIsStoppedAfterTheTimeout) {
  const auto r = run_with_a_participant_that_goes_silent("zmq");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 15);
  EXPECT_NE(r.output.find("participant 'body' sent nothing in 2 s at sync point 10"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("raise transport.timeout"), std::string::npos) << r.output;
}

// A participant that never connects: /bin/sleep in its place (over MPI it never
// starts MPI either, so the coupler's intercommunicator with it never forms).
RunResult run_with_a_participant_that_never_connects(const std::string& transport) {
  CaseOptions o;
  o.transport = transport;
  o.connect_timeout = 2;
  o.windows = 5;
  o.elements = 10;
  o.executable["fluid"] = "/bin/sleep";
  o.extra_args["fluid"] = "\"60\"";
  const auto dir = write_case("noconnect-" + transport, o);
  // /bin/sleep gets "--elements 10 60": give it a plain argument list instead.
  std::string text = read_file(dir / "case.yaml");
  const auto pos = text.find("[--elements, \"10\", \"60\"]");
  EXPECT_NE(pos, std::string::npos);
  if (pos != std::string::npos) text.replace(pos, std::strlen("[--elements, \"10\", \"60\"]"), "[\"60\"]");
  std::ofstream(dir / "case.yaml") << text;
  return run_pfc(dir);
}

TEST(CoupledRunFaults, ParticipantThatNeverConnectsIsNamed) {
  const auto r = run_with_a_participant_that_never_connects("zmq");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 12);
  EXPECT_NE(r.output.find("participant 'fluid' did not connect in 2 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("connect_timeout"), std::string::npos) << r.output;
}

TEST(CoupledRunFaults, ParticipantThatNeverConnectsToAnMpiJobIsNamed) {
  const auto r = run_with_a_participant_that_never_connects("mpi");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 15);
  EXPECT_NE(r.output.find("participant 'fluid' did not connect in 2 s"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("connect_timeout"), std::string::npos) << r.output;
}

TEST(CoupledRunFaults, ParticipantReportingAnErrorStopsEveryone) {
  CaseOptions o;
  o.windows = 10;
  o.elements = 10;
  o.extra_args["fluid"] = "--fail-at-window, \"3\"";
  const auto dir = write_case("fail", o);
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'fluid' reported an error at sync point 3"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("--fail-at-window"), std::string::npos) << r.output;
}

// body announces offers that differ from the case file: refused at connect.
RunResult run_with_a_participant_refused_at_connect(const std::string& transport) {
  CaseOptions o;
  o.transport = transport;
  o.timeout = 3;
  o.windows = 5;
  o.elements = 10;
  o.extra_args["body"] = "--offers, body_kinematics, --offers, body_pressure";
  return run_pfc(write_case("mismatch-" + transport, o));
}

TEST(CoupledRunFaults, HandshakeRefusesParticipantWhoseFieldsDifferFromTheCase) {
  const auto r = run_with_a_participant_refused_at_connect("zmq");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("participant 'body'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("refused at connect: it offers [body_kinematics, body_pressure], the case file says "
                          "[body_kinematics]"),
            std::string::npos)
      << r.output;
}

// In an MPI job the run's end is MPI_Finalize, which waits for every program of
// the job: a participant that hangs, or one still waiting for its welcome when
// another is refused, must not hold the job after the coupler has failed.
TEST(CoupledRunFaults, SilentParticipantInAnMpiJobEndsTheJobAfterTheTimeout) {
  const auto r = run_with_a_participant_that_goes_silent("mpi");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 2 * 2 + 15) << "silence timeout, then the failed job's bounded end";
  EXPECT_NE(r.output.find("participant 'body' sent nothing in 2 s at sync point 10"), std::string::npos) << r.output;
}

TEST(CoupledRunFaults, HandshakeRefusalInAnMpiJobEndsTheJob) {
  const auto r = run_with_a_participant_refused_at_connect("mpi");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, 2 * 3 + 15);
  EXPECT_NE(r.output.find("participant 'body'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("refused at connect: it offers [body_kinematics, body_pressure]"), std::string::npos)
      << r.output;
}

TEST(CoupledRunFaults, KilledParticipantInAnMpiJobIsNamedAndTheTraceStaysReadable) {
  CaseOptions o;
  o.transport = "mpi";
  o.timeout = 5;
  o.elements = 1000;
  o.windows = 60;
  o.extra_args["dem"] = "--die-at-window, \"30\"";
  const auto dir = write_case("mpi-killed", o);
  const auto r = run_pfc(dir);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(r.seconds, o.timeout + 10);
  // mpirun stops the whole job when one process dies; pfc names the participant behind the rank.
  EXPECT_NE(r.output.find("participant 'dem' was killed by signal 9"), std::string::npos) << r.output;
  // The trace is readable, and every window that all three acknowledged holds
  // its 5 data messages (protocols/README.md: copies reach the coupler before
  // the ack that completes their window; copies of later windows may still
  // have been in a participant's batch when mpirun stopped the job).
  expect_acknowledged_windows_complete(dir / "trace.h5", 10, 30);
}
