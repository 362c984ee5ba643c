// A malformed message reaching a participant ends its run like any other
// failure: the client library reports it to the coupler (one error message
// naming the participant and what was wrong) and throws MalformedMessage, and
// a participant program exits with exit_code::kInternalError. The coupler here
// is a real ZeroMQ ROUTER socket speaking the wire protocol, so the client
// library and its ZeroMQ transport are the real ones.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "pfc/client/participant.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using pfc::protocol::Header;
using pfc::protocol::Message;
using pfc::protocol::MessageKind;

namespace {

fs::path fresh_dir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("pfc-" + name + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string text_of(const Message& m) {
  return std::string(reinterpret_cast<const char*>(m.payload.data()), m.payload.size());
}

// The coupler's side of the ZeroMQ transport: a ROUTER socket; every frame is
// one ZeroMQ message, a message with a small payload is one frame.
class FakeCoupler {
 public:
  explicit FakeCoupler(const fs::path& dir) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.bind("ipc://" + (dir / "coupler.ipc").string());
    endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  }
  const std::string& endpoint() const { return endpoint_; }

  // The next message of a participant, decoded, or nothing within `timeout`.
  std::optional<Message> receive(std::chrono::milliseconds timeout = 10s) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, timeout) == 0) return std::nullopt;
    zmq::message_t id, body;
    (void)socket_.recv(id);
    (void)socket_.recv(body);
    from_ = id.to_string();
    return pfc::protocol::decode_message(static_cast<const std::byte*>(body.data()), body.size());
  }
  const std::string& last_sender() const { return from_; }

  void send_frame(const std::string& to, const void* data, std::size_t size) {
    socket_.send(zmq::buffer(to), zmq::send_flags::sndmore);
    socket_.send(zmq::buffer(data, size), zmq::send_flags::none);
  }
  void send(const std::string& to, MessageKind kind, const std::string& text = {}) {
    Header h;
    h.kind = kind;
    h.sender = pfc::protocol::kCoupler;
    h.receiver = 0;
    if (!text.empty()) pfc::protocol::describe_payload(h, pfc::protocol::ElementType::u8, {text.size()}, text.data());
    const auto bytes = pfc::protocol::encode_message(h, text.data());
    send_frame(to, bytes.data(), bytes.size());
  }
  // Waits for the hello of `name` and welcomes it as participant 0 of a run
  // of three windows of 1 ms; peer "dem" (index 1) sends it particle_state in
  // each window, and it sends `offers` to "dem".
  pfc::protocol::Hello welcome(const std::string& name, std::vector<std::string> offers = {},
                               std::chrono::milliseconds timeout = 10s) {
    const auto hello = receive(timeout);
    EXPECT_TRUE(hello && hello->header.kind == MessageKind::hello) << "no hello from " << name;
    if (!hello) return {};
    const auto said = pfc::protocol::decode_hello(text_of(*hello));
    pfc::protocol::Welcome w;
    w.participant_index = 0;
    w.fields = {{"particle_state", 0}};
    for (const auto& field : offers) {
      const auto id = static_cast<std::uint32_t>(w.fields.size());
      w.fields.push_back({field, id});
      w.outputs.push_back({id, {1}});
    }
    w.window = 1e-3;
    w.end_time = 3e-3;
    w.num_windows = 3;
    w.case_name = "malformed";
    w.peers = {{name, said.data_endpoint}, {"dem", ""}};
    w.inputs = {{0, 1, 0}};
    send(name, MessageKind::welcome, pfc::protocol::encode_welcome(w));
    return said;
  }

  // A header frame the participant must refuse: a valid advance with one byte
  // of its sync point changed after the header checksum was computed.
  void send_corrupted_header(const std::string& to) {
    Header h;
    h.kind = MessageKind::advance;
    h.sender = pfc::protocol::kCoupler;
    h.sync_point = 0;
    std::byte wire[pfc::protocol::kHeaderSize];
    pfc::protocol::encode_header(h, wire);
    wire[16] = std::byte{0x7f};
    send_frame(to, wire, sizeof wire);
  }

 private:
  zmq::context_t context_{1};
  zmq::socket_t socket_{context_, zmq::socket_type::router};
  std::string endpoint_;
  std::string from_;
};

pfc::client::ConnectOptions options_for(const FakeCoupler& coupler, const std::string& name) {
  pfc::client::ConnectOptions o;
  o.participant = name;
  o.transport = "zmq";
  o.endpoint = coupler.endpoint();
  o.timeout = 1ms;  // heartbeat() sends at once: a message after the report to observe
  return o;
}

// What a participant's thread saw: the exception next_window() threw.
struct Outcome {
  std::string type;  // "MalformedMessage", "RunStopped", "none", "other: ..."
  std::string what;
};

// The participant's thread. A failed assertion leaves the test while it may
// still wait for a message: then it is left to end with the test's process.
class ParticipantThread {
 public:
  template <class F>
  explicit ParticipantThread(F f) : outcome_(std::make_shared<Outcome>()), thread_(f, outcome_) {}
  ~ParticipantThread() {
    if (thread_.joinable()) thread_.detach();
  }
  const Outcome& join() {
    thread_.join();
    return *outcome_;
  }

 private:
  std::shared_ptr<Outcome> outcome_;
  std::thread thread_;
};

// Connects `name`, waits for its first window, then (after any exception)
// calls fail() once more and sends a heartbeat: the coupler must see the
// heartbeat next, not a second error.
ParticipantThread run_participant(const pfc::client::ConnectOptions& options) {
  return ParticipantThread([options](std::shared_ptr<Outcome> result) {
    Outcome& out = *result;
    try {
      pfc::client::Participant p("fluid", {}, {"particle_state"}, options);
      try {
        pfc::client::Window w;
        p.next_window(w);
        out.type = "none";
      } catch (const pfc::client::MalformedMessage& e) {
        out = {"MalformedMessage", e.what()};
      } catch (const pfc::client::RunStopped& e) {
        out = {"RunStopped", e.what()};
      }
      p.fail("a second report, which must not be sent");
      std::this_thread::sleep_for(2ms);  // past the heartbeat's rate limit of timeout / 4
      p.heartbeat();
    } catch (const std::exception& e) {
      out = {"other", e.what()};
    }
  });
}

}  // namespace

TEST(ParticipantErrors, CorruptedHeaderFromTheCouplerIsReportedOnceAndThrown) {
  const auto dir = fresh_dir("malformed-coupler");
  FakeCoupler coupler(dir);
  auto participant = run_participant(options_for(coupler, "fluid"));
  coupler.welcome("fluid");
  coupler.send_corrupted_header("fluid");

  const auto report = coupler.receive();
  ASSERT_TRUE(report.has_value()) << "the participant reported nothing";
  EXPECT_EQ(report->header.kind, MessageKind::error);
  EXPECT_EQ(report->header.sender, 0u) << "reported under its index in the run";
  const std::string text = text_of(*report);
  EXPECT_NE(text.find("participant 'fluid' received a malformed message while waiting for window 0: corrupted "
                      "header: checksum"),
            std::string::npos)
      << text;
  const auto next = coupler.receive();
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->header.kind, MessageKind::heartbeat)
      << "fail() after the report must send nothing: " << text_of(*next);
  const Outcome& outcome = participant.join();
  EXPECT_EQ(outcome.type, "MalformedMessage") << outcome.what;
  EXPECT_EQ(outcome.what, text);
  fs::remove_all(dir);
}

TEST(ParticipantErrors, TruncatedFrameFromAPeerIsReportedAndThrown) {
  const auto dir = fresh_dir("malformed-peer");
  FakeCoupler coupler(dir);
  auto participant = run_participant(options_for(coupler, "fluid"));
  const auto hello = coupler.welcome("fluid");
  // Peer "dem" sends its data straight to the participant's data socket: 40
  // bytes where a header alone is 96.
  zmq::context_t context(1);
  zmq::socket_t peer(context, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::routing_id, "dem");
  peer.set(zmq::sockopt::linger, 0);
  peer.connect(hello.data_endpoint);
  const std::byte garbage[40] = {};
  peer.send(zmq::buffer(garbage, sizeof garbage), zmq::send_flags::none);

  const auto report = coupler.receive();
  ASSERT_TRUE(report.has_value()) << "the participant reported nothing";
  EXPECT_EQ(report->header.kind, MessageKind::error);
  const std::string text = text_of(*report);
  EXPECT_NE(text.find("participant 'fluid' received a malformed message while waiting for window 0: "),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("40 bytes"), std::string::npos) << "the decoder's own words on what was wrong: " << text;
  const Outcome& outcome = participant.join();
  EXPECT_EQ(outcome.type, "MalformedMessage") << outcome.what;
  fs::remove_all(dir);
}

// The coupler's error is not answered with one: the run is over, the coupler knows why.
TEST(ParticipantErrors, ErrorFromTheCouplerIsRunStoppedAndNotReportedBack) {
  const auto dir = fresh_dir("stopped");
  FakeCoupler coupler(dir);
  auto participant = run_participant(options_for(coupler, "fluid"));
  coupler.welcome("fluid");
  coupler.send("fluid", MessageKind::error, "participant 'dem' did not answer for 30 s");
  const auto next = coupler.receive();
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->header.kind, MessageKind::heartbeat) << "a report after the coupler's error: " << text_of(*next);
  const Outcome& outcome = participant.join();
  EXPECT_EQ(outcome.type, "RunStopped") << outcome.what;
  EXPECT_NE(outcome.what.find("the coupler stopped the run: participant 'dem' did not answer for 30 s"),
            std::string::npos)
      << outcome.what;
  fs::remove_all(dir);
}

// -----------------------------------------------------------------------------
// A participant program: pfc-dummy, the template every backend follows.

namespace {

struct Child {
  pid_t pid = -1;
  fs::path output;
};

// Starts program `exe` of PFC_BIN_DIR as participant "fluid" of `coupler`,
// with its output in dir/<exe>.out.
Child start_program(const FakeCoupler& coupler, const fs::path& dir, const std::string& program,
                    std::vector<std::string> args, std::vector<std::string> env = {}) {
  const std::string exe = std::string(PFC_BIN_DIR) + "/" + program;
  Child c;
  c.output = dir / (program + ".out");
  if (!fs::exists(exe)) {
    ADD_FAILURE() << exe << " is missing: build the target " << program;
    return c;
  }
  // Everything the child needs is prepared before fork(): this process has
  // ZeroMQ's threads, the child only execs.
  env.insert(env.end(), {"PFC_PARTICIPANT=fluid", "PFC_TRANSPORT=zmq", "PFC_ENDPOINT=" + coupler.endpoint()});
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PFC_", 4) != 0) env.emplace_back(*e);
  std::vector<char*> envp;
  for (auto& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  args.insert(args.begin(), exe);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int out = ::open(c.output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(out, 1);
    ::dup2(out, 2);
    ::execve(exe.c_str(), argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(out);
  return c;
}

Child start_dummy(const FakeCoupler& coupler, const fs::path& dir) {
  return start_program(coupler, dir, "pfc-dummy", {"--role", "fluid", "--needs", "particle_state"});
}

// The exit code, or -1 if it had not ended within `timeout` (then it is killed).
int exit_code_of(const Child& c, std::chrono::seconds timeout = 20s) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  int status = 0;
  while (::waitpid(c.pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(c.pid, SIGKILL);
      ::waitpid(c.pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(10ms);
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST(ParticipantErrors, DummyReportsAMalformedFrameAndExitsWithTheInternalErrorCode) {
  const auto dir = fresh_dir("malformed-dummy");
  FakeCoupler coupler(dir);
  const Child dummy = start_dummy(coupler, dir);
  ASSERT_GT(dummy.pid, 0);
  coupler.welcome("fluid");
  coupler.send_corrupted_header("fluid");
  const auto report = coupler.receive();
  ASSERT_TRUE(report.has_value()) << read_file(dummy.output);
  EXPECT_EQ(report->header.kind, MessageKind::error);
  EXPECT_NE(text_of(*report).find("participant 'fluid' received a malformed message while waiting for window 0"),
            std::string::npos)
      << text_of(*report);
  EXPECT_EQ(exit_code_of(dummy), pfc::exit_code::kInternalError) << read_file(dummy.output);
  EXPECT_NE(read_file(dummy.output).find("pfc-dummy: internal error: participant 'fluid' received a malformed message"),
            std::string::npos)
      << read_file(dummy.output);
  fs::remove_all(dir);
}

TEST(ParticipantErrors, DummyStoppedByTheCouplerExitsWithTheRunStoppedCode) {
  const auto dir = fresh_dir("stopped-dummy");
  FakeCoupler coupler(dir);
  const Child dummy = start_dummy(coupler, dir);
  ASSERT_GT(dummy.pid, 0);
  coupler.welcome("fluid");
  coupler.send("fluid", MessageKind::error, "participant 'dem' reported an error");
  EXPECT_EQ(exit_code_of(dummy), pfc::exit_code::kRunStopped) << read_file(dummy.output);
  fs::remove_all(dir);
}

// pfcFluidFoam, which once ended in std::terminate here: the real OpenFOAM
// application on the settling_sphere case's fluid, meshed with blockMesh.
TEST(ParticipantErrors, PfcFluidFoamReportsAMalformedFrameAndExitsWithTheInternalErrorCode) {
  if (!fs::exists(std::string(PFC_BIN_DIR) + "/pfcFluidFoam")) {
    if (std::getenv("CI")) FAIL() << "pfcFluidFoam is not built (OpenFOAM not found)";
    GTEST_SKIP() << "pfcFluidFoam is not built (OpenFOAM not found)";
  }
  const auto dir = fresh_dir("malformed-fluid");
  fs::copy(fs::path(PFC_SOURCE_DIR) / "cases" / "settling_sphere" / "fluid", dir / "fluid",
           fs::copy_options::recursive);
  const std::string mesh = "WM_PROJECT_DIR=${WM_PROJECT_DIR:-/usr/share/openfoam} blockMesh -case " +
                           (dir / "fluid").string() + " > " + (dir / "blockMesh.log").string() + " 2>&1";
  ASSERT_EQ(std::system(mesh.c_str()), 0) << "blockMesh failed, see " << (dir / "blockMesh.log");
  FakeCoupler coupler(dir);
  const Child fluid = start_program(coupler, dir, "pfcFluidFoam", {"-case", (dir / "fluid").string()},
                                    {"WM_PROJECT_DIR=/usr/share/openfoam"});
  ASSERT_GT(fluid.pid, 0);
  const auto hello = coupler.welcome("fluid", {"particle_forces"}, 60s);
  ASSERT_EQ(hello.name, "fluid") << read_file(fluid.output);
  coupler.send_corrupted_header("fluid");
  const auto report = coupler.receive(30s);
  ASSERT_TRUE(report.has_value()) << read_file(fluid.output);
  EXPECT_EQ(report->header.kind, MessageKind::error);
  EXPECT_NE(text_of(*report).find("participant 'fluid' received a malformed message while waiting for window 0"),
            std::string::npos)
      << text_of(*report);
  EXPECT_EQ(exit_code_of(fluid, 60s), pfc::exit_code::kInternalError) << read_file(fluid.output);
  EXPECT_NE(read_file(fluid.output)
                .find("pfcFluidFoam: internal error (a bug of pfcFluidFoam; please report it): "
                      "participant 'fluid' received a malformed message"),
            std::string::npos)
      << read_file(fluid.output);
  fs::remove_all(dir);
}
