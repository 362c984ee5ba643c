// The coupler in-process, against a hub whose participants are scripted in the
// test (FakeHub): the schedule it follows (welcomes, which steps get an advance
// and when, the acks it walks through, the bye), the bounded waits (naming the
// participant, the sync point and what the coupler waited for) and the failure
// messages for a malformed message, a wrong sender, an unknown field and a
// participant's own error. Real case files (load_case), the real coupling
// scheme and the real codec; only the transport is replaced.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <chrono>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "pfc/core/case_config.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/coupler/coupler.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"
#include "pfc/transport/transport.hpp"

namespace fs = std::filesystem;

namespace {

using pfc::protocol::ElementType;
using pfc::protocol::Header;
using pfc::protocol::MessageKind;
using pfc::transport::HubMessage;
using ::testing::HasSubstr;
using Milliseconds = std::chrono::milliseconds;

struct Sent {
  int participant;
  Header header;
  std::string payload;
};

// A hub whose participants are the test's script: it reacts to each message the
// coupler sends (`on_send`) by queueing what the participants would answer, and
// hands the queue out, one message per receive(). `log` lists both directions
// in order ("-> a advance 0", "<- b ack 0").
class FakeHub final : public pfc::transport::HubTransport {
 public:
  explicit FakeHub(std::vector<std::string> names) : names_(std::move(names)) {}

  std::string endpoint() const override { return "fake://hub"; }

  void send(int p, const Header& h, const void* payload) override {
    Sent s{p, h, payload ? std::string(static_cast<const char*>(payload), h.payload_bytes) : std::string()};
    log.push_back(fmt::format("-> {} {} {}", names_.at(p), pfc::protocol::to_string(h.kind), sync_point(h)));
    sent.push_back(s);
    if (on_send) on_send(*this, s);
  }

  bool receive(Milliseconds timeout, int& p, HubMessage& m) override {
    if (inbox_.empty()) {
      std::this_thread::sleep_for(std::min(timeout, Milliseconds(2)));
      return false;
    }
    Queued q = std::move(inbox_.front());
    inbox_.pop_front();
    if (!q.malformed.empty()) throw pfc::transport::MalformedMessage(q.participant, q.malformed);
    log.push_back(fmt::format("<- {} {} {}", names_.at(q.participant), pfc::protocol::to_string(q.message.header.kind),
                              sync_point(q.message.header)));
    p = q.participant;
    m = std::move(q.message);
    return true;
  }

  void flush(Milliseconds) override {}

  // What participant p sends (its header's sender is p unless `sender` says otherwise).
  void queue(int p, MessageKind kind, std::uint64_t sync_point = pfc::protocol::kNoSyncPoint,
             const std::string& text = {}, int sender = -1) {
    Header h;
    h.kind = kind;
    h.sender = static_cast<std::uint16_t>(sender >= 0 ? sender : p);
    h.sync_point = sync_point;
    if (!text.empty()) pfc::protocol::describe_payload(h, ElementType::u8, {text.size()}, text.data());
    queue(p, h, text.data());
  }
  void queue(int p, const Header& h, const void* payload) {
    Queued q;
    q.participant = p;
    q.message.header = h;
    if (h.payload_bytes) q.message.payload.push_back(pfc::transport::Frame::copy_of(payload, h.payload_bytes));
    inbox_.push_back(std::move(q));
  }
  // An ack of window k with the payload bytes written per field (i64 per field id).
  void queue_ack(int p, std::uint64_t k, const std::vector<std::int64_t>& bytes_per_field) {
    Header h;
    h.kind = MessageKind::ack;
    h.sender = static_cast<std::uint16_t>(p);
    h.sync_point = k;
    pfc::protocol::describe_payload(h, ElementType::i64, {bytes_per_field.size()}, bytes_per_field.data());
    queue(p, h, bytes_per_field.data());
  }
  void queue_malformed(int p, const std::string& what) {
    Queued q;
    q.participant = p;
    q.malformed = what;
    inbox_.push_back(std::move(q));
  }
  void queue_hello(int p, const std::string& name, const std::string& role, std::vector<std::string> offers,
                   std::vector<std::string> needs) {
    pfc::protocol::Hello hello;
    hello.name = name;
    hello.role = role;
    hello.protocol_version = pfc::protocol::kVersion;
    hello.offers = std::move(offers);
    hello.needs = std::move(needs);
    hello.pid = 1234;
    hello.host = "test";
    hello.data_endpoint = "fake://" + name;
    queue(p, MessageKind::hello, pfc::protocol::kNoSyncPoint, pfc::protocol::encode_hello(hello),
          pfc::protocol::kCoupler);  // a hello comes before the participant knows its index
  }

  std::vector<Sent> sent;
  std::vector<std::string> log;
  std::function<void(FakeHub&, const Sent&)> on_send;

 private:
  static std::string sync_point(const Header& h) {
    return h.sync_point == pfc::protocol::kNoSyncPoint ? "-" : std::to_string(h.sync_point);
  }
  struct Queued {
    int participant = 0;
    HubMessage message;
    std::string malformed;  // non-empty: receive() throws MalformedMessage
  };
  std::vector<std::string> names_;
  std::deque<Queued> inbox_;
};

// A case folder with a case file; participants run /bin/sh (never started here).
class CouplerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "pfc_coupler_XXXXXX").string();
    ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { fs::remove_all(dir_); }

  pfc::CaseConfig load(const std::string& body) {
    const fs::path file = dir_ / "case.yaml";
    std::ofstream(file) << "pfc_case: 1\ntime:\n  window: 1.0e-3\n  end: 3.0e-3\n"
                        << "transport:\n  timeout: 0.3\n  connect_timeout: 0.3\n"
                        << body;
    return pfc::load_case(file.string());
  }

  // fluid and dem exchanging forces and state; serial order fluid, dem: the
  // fluid's window 0 starts by an advance, every other step by its data.
  pfc::CaseConfig fluid_dem() {
    return load(R"(participants:
  - {name: fluid, role: fluid, executable: /bin/sh, dt: 1.0e-3, offers: [forces], needs: [state]}
  - {name: dem, role: dem, executable: /bin/sh, dt: 1.0e-3, offers: [state], needs: [forces]}
)");
  }
  void hellos(FakeHub& hub) {
    hub.queue_hello(0, "fluid", "fluid", {"forces"}, {"state"});
    hub.queue_hello(1, "dem", "dem", {"state"}, {"forces"});
  }

  // The failure message of a run that must fail.
  static std::string failure(pfc::coupler::Coupler& coupler) {
    try {
      coupler.run();
    } catch (const pfc::UserError& e) {
      return e.what();
    }
    ADD_FAILURE() << "the run did not fail";
    return {};
  }

  fs::path dir_;
};

// Participants that answer every bye with theirs.
void answer_byes(FakeHub& hub, const Sent& s) {
  if (s.header.kind == MessageKind::bye) hub.queue(s.participant, MessageKind::bye);
}

TEST_F(CouplerTest, FollowsTheScheduleThroughTheAcks) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  // fluid's window 0 starts on the advance; then, as the data would flow:
  // dem's window k after fluid's, fluid's window k+1 after dem's k.
  hub.on_send = [&](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance)
      for (std::uint64_t k = 0; k < 3; ++k) {
        h.queue_ack(0, k, {800, 0});
        h.queue_ack(1, k, {0, 8000});
      }
    answer_byes(h, s);
  };
  pfc::coupler::Coupler coupler(config, hub);
  const auto summary = coupler.run();

  EXPECT_EQ(summary.windows, 3u);
  EXPECT_EQ(summary.bytes_per_field, (std::vector<std::uint64_t>{3 * 800, 3 * 8000}));
  EXPECT_EQ(summary.bytes_exchanged, 3u * 800 + 3u * 8000) << "each field has one consumer";
  // The coupler's messages: a welcome each, one advance, a bye each.
  std::vector<std::string> from_coupler;
  for (const auto& line : hub.log)
    if (line.rfind("->", 0) == 0) from_coupler.push_back(line);
  EXPECT_EQ(from_coupler, (std::vector<std::string>{"-> fluid welcome -", "-> dem welcome -", "-> fluid advance 0",
                                                    "-> fluid bye -", "-> dem bye -"}));
  // Each welcome carries its participant's schedule.
  const auto welcome = pfc::protocol::decode_welcome(hub.sent.at(1).payload);
  EXPECT_EQ(welcome.participant_index, 1u);
  EXPECT_EQ(welcome.num_windows, 3u);
  ASSERT_EQ(welcome.inputs.size(), 1u);
  EXPECT_EQ(welcome.inputs[0].from, 0u);
  EXPECT_EQ(welcome.inputs[0].lag, 0u) << "dem uses the forces of the same window";
  ASSERT_EQ(welcome.peers.size(), 2u);
  EXPECT_EQ(welcome.peers[0].data_endpoint, "fake://fluid");
  const auto fluid_welcome = pfc::protocol::decode_welcome(hub.sent.at(0).payload);
  ASSERT_EQ(fluid_welcome.inputs.size(), 1u);
  EXPECT_EQ(fluid_welcome.inputs[0].lag, 1u) << "fluid uses the state of the previous window";
  ASSERT_EQ(fluid_welcome.outputs.size(), 1u);
  EXPECT_EQ(fluid_welcome.outputs[0].to, (std::vector<std::uint16_t>{1}));
}

// A step whose participant receives nothing before it gets an advance in every
// window, and only once the step before it is acknowledged.
TEST_F(CouplerTest, AdvancesAStepWithoutDataOnlyAfterTheStepBeforeIt) {
  const auto config = load(R"(scheme:
  order: [consumer, source]
participants:
  - {name: source, role: fluid, executable: /bin/sh, dt: 1.0e-3, offers: [x]}
  - {name: consumer, role: dem, executable: /bin/sh, dt: 1.0e-3, needs: [x]}
)");
  FakeHub hub({"source", "consumer"});
  hub.queue_hello(0, "source", "fluid", {"x"}, {});
  hub.queue_hello(1, "consumer", "dem", {}, {"x"});
  hub.on_send = [](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance) {
      h.queue_ack(s.participant, s.header.sync_point, {0});
      // consumer's window k+1 starts with source's x of window k
      if (s.participant == 0 && s.header.sync_point + 1 < 3) h.queue_ack(1, s.header.sync_point + 1, {0});
    }
    answer_byes(h, s);
  };
  pfc::coupler::Coupler coupler(config, hub);
  coupler.run();
  std::vector<std::string> walk;
  for (const auto& line : hub.log)
    if (line.find("advance") != std::string::npos || line.find("ack") != std::string::npos) walk.push_back(line);
  EXPECT_EQ(walk,
            (std::vector<std::string>{"-> consumer advance 0", "<- consumer ack 0", "-> source advance 0",
                                      "<- source ack 0", "<- consumer ack 1", "-> source advance 1", "<- source ack 1",
                                      "<- consumer ack 2", "-> source advance 2", "<- source ack 2"}));
}

TEST_F(CouplerTest, SilenceNamesTheParticipantTheSyncPointAndTheWait) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  hub.on_send = [](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance) {
      h.queue_ack(0, 0, {8, 0});
      h.queue_ack(1, 0, {0, 8});
      h.queue_ack(0, 1, {8, 0});  // dem never acknowledges window 1
    }
  };
  pfc::coupler::Coupler coupler(config, hub);
  const std::string message = failure(coupler);
  EXPECT_THAT(message, HasSubstr("participant 'dem' sent nothing in 0.3 s at sync point 1 (t = 0.001 s) while the "
                                 "coupler was waiting for its ack of window 1"));
  EXPECT_THAT(message, HasSubstr("raise transport.timeout in " + config.path));
  // Everyone is told why.
  int errors = 0;
  for (const auto& s : hub.sent)
    if (s.header.kind == MessageKind::error) {
      ++errors;
      EXPECT_EQ(s.payload, message);
    }
  EXPECT_EQ(errors, 2);
}

TEST_F(CouplerTest, AParticipantThatNeverConnectsIsNamed) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hub.queue_hello(0, "fluid", "fluid", {"forces"}, {"state"});
  pfc::coupler::Coupler coupler(config, hub);
  const std::string message = failure(coupler);
  EXPECT_THAT(message, HasSubstr("participant 'dem' did not connect in 0.3 s during start-up while the coupler was "
                                 "waiting for every participant to connect and say hello"));
  EXPECT_THAT(message, HasSubstr("transport.connect_timeout"));
}

TEST_F(CouplerTest, AMalformedMessageNamesItsSender) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  hub.on_send = [](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance) {
      h.queue_ack(0, 0, {8, 0});
      h.queue_malformed(1, "payload checksum mismatch");
    }
  };
  pfc::coupler::Coupler coupler(config, hub);
  EXPECT_THAT(
      failure(coupler),
      HasSubstr("participant 'dem' sent a malformed message at sync point 0 (t = 0 s): payload checksum mismatch"));
}

TEST_F(CouplerTest, AMessageClaimingAnotherSenderIsRefused) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  hub.on_send = [](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance) h.queue(1, MessageKind::heartbeat, 0, {}, /*sender=*/0);
  };
  pfc::coupler::Coupler coupler(config, hub);
  EXPECT_THAT(failure(coupler),
              HasSubstr("participant 'dem' sent a heartbeat message claiming to be participant 0 at sync point 0"));
}

TEST_F(CouplerTest, DataOfAnUnknownFieldIsRefused) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  hub.on_send = [](FakeHub& h, const Sent& s) {
    if (s.header.kind != MessageKind::advance) return;
    const std::vector<double> values{1.0, 2.0};
    Header d;
    d.kind = MessageKind::data;
    d.sender = 0;
    d.field = 7;  // the case has two fields
    d.sync_point = 0;
    pfc::protocol::describe_payload(d, ElementType::f64, {values.size()}, values.data());
    h.queue(0, d, values.data());
  };
  pfc::coupler::Coupler coupler(config, hub);
  EXPECT_THAT(failure(coupler), HasSubstr("participant 'fluid' sent data of unknown field id 7 at sync point 0"));
}

TEST_F(CouplerTest, AParticipantsErrorEndsTheRunWithItsText) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  hub.on_send = [](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance) {
      h.queue_ack(0, 0, {8, 0});
      h.queue(1, MessageKind::error, 0, "dem: particle left the domain");
    }
  };
  pfc::coupler::Coupler coupler(config, hub);
  EXPECT_THAT(
      failure(coupler),
      HasSubstr("participant 'dem' reported an error at sync point 0 (t = 0 s): dem: particle left the domain"));
  for (const auto& s : hub.sent)
    EXPECT_FALSE(s.header.kind == MessageKind::error && s.participant == 1) << "dem has stopped: not told again";
}

TEST_F(CouplerTest, ADeadProcessIsNamedWithHowItEnded) {
  const auto config = fluid_dem();
  FakeHub hub({"fluid", "dem"});
  hellos(hub);
  bool dem_dead = false;
  hub.on_send = [&](FakeHub& h, const Sent& s) {
    if (s.header.kind == MessageKind::advance) {
      h.queue_ack(0, 0, {8, 0});
      dem_dead = true;
    }
  };
  pfc::coupler::Coupler coupler(config, hub, nullptr, [&](int p) -> std::optional<std::string> {
    if (p == 1 && dem_dead) return std::string("was killed by signal 9 (SIGKILL)");
    return std::nullopt;
  });
  EXPECT_THAT(failure(coupler), HasSubstr("participant 'dem' was killed by signal 9 (SIGKILL) at sync point 0"));
}

}  // namespace
