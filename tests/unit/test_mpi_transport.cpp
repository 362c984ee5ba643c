// The MPI transport on its own, in a real MPMD job of two applications of this
// test program (`mpirun -np 1 ... : -np 1 ...`): the coupler's hub
// (application 0) and one participant's client (application 1) exchange what
// a run exchanges (a hello, trace copies in a batch and in chunks with a
// checksum trailer, a control message in chunks, the coupler's large welcome)
// and the hub names the participant whose message does not check out. The
// protocol logic is so tested without the coupler and the client library.
// MpiTransport.HubAndClientInAnMpmdJob starts the job; the MpiJob.* tests are
// its two sides and skip themselves outside it.
#include <gtest/gtest.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <string>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/transport/transport.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace {

using namespace std::chrono_literals;
using pfc::protocol::ElementType;
using pfc::protocol::Header;
using pfc::protocol::MessageKind;
using pfc::transport::HubMessage;

constexpr const char* kInsideJob = "PFC_MPI_UNIT_JOB";
constexpr std::size_t kLargeDoubles = 400000;     // 3.2 MB: four chunks and a trailer
constexpr std::size_t kWelcomeBytes = 300 << 10;  // more than kInlineBytes: header and chunks

bool inside_job() { return std::getenv(kInsideJob) != nullptr; }

std::vector<double> ramp(std::size_t n, double start) {
  std::vector<double> v(n);
  std::iota(v.begin(), v.end(), start);
  return v;
}

std::string text_of_size(std::size_t n) {
  std::string s(n, ' ');
  for (std::size_t i = 0; i < n; ++i) s[i] = static_cast<char>('a' + i % 26);
  return s;
}

Header control(MessageKind kind, std::uint16_t sender, const std::string& text) {
  Header h;
  h.kind = kind;
  h.sender = sender;
  if (!text.empty()) pfc::protocol::describe_payload(h, ElementType::u8, {text.size()}, text.data());
  return h;
}

Header data(std::uint32_t field, std::size_t n) {
  Header h;
  h.kind = MessageKind::data;
  h.sender = 0;
  h.field = field;
  pfc::protocol::describe_shape(h, ElementType::f64, {n});
  return h;
}

HubMessage next_message(pfc::transport::HubTransport& hub) {
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  int p = -1;
  HubMessage m;
  while (std::chrono::steady_clock::now() < deadline)
    if (hub.receive(100ms, p, m)) {
      EXPECT_EQ(p, 0);
      return m;
    }
  ADD_FAILURE() << "no message from the participant within 20 s";
  return m;
}

std::string text_of(const HubMessage& m) {
  const auto bytes = m.payload_bytes();
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

TEST(MpiTransport, HubAndClientInAnMpmdJob) {
  if (inside_job()) GTEST_SKIP() << "this test starts the job; inside it, the MpiJob tests run";
  const std::string self = std::filesystem::read_symlink("/proc/self/exe").string();
  const std::string app = " -x " + std::string(kInsideJob) + "=1 -np 1 " + self + " --gtest_color=no --gtest_filter=";
  const std::string command = "mpirun --allow-run-as-root --oversubscribe --bind-to none --mca mpi_yield_when_idle 1" +
                              app + "MpiJob.Coupler :" + app + "MpiJob.Participant 2>&1";
  FILE* job = ::popen(command.c_str(), "r");
  ASSERT_NE(job, nullptr) << command;
  std::string output;
  std::array<char, 4096> buffer;
  while (std::fgets(buffer.data(), buffer.size(), job)) output += buffer.data();
  const int status = ::pclose(job);
  ASSERT_TRUE(WIFEXITED(status)) << output;
  EXPECT_EQ(WEXITSTATUS(status), 0) << command << "\n" << output;
  std::size_t passed = 0;
  for (auto pos = output.find("[  PASSED  ] 1 test."); pos != std::string::npos;
       pos = output.find("[  PASSED  ] 1 test.", pos + 1))
    ++passed;
  EXPECT_EQ(passed, 2u) << "both sides of the job must run and pass:\n" << output;
  EXPECT_EQ(output.find("[  SKIPPED ]"), std::string::npos) << output;
}

TEST(MpiJob, Coupler) {
  if (!inside_job()) GTEST_SKIP() << "runs inside the MPI job of MpiTransport.HubAndClientInAnMpmdJob";
  pfc::transport::HubOptions options;
  options.config.type = "mpi";
  options.config.connect_timeout = 30;
  options.participants = {"p"};
  options.run_directory = std::filesystem::temp_directory_path().string();
  options.case_file = "(test_mpi_transport)";
  auto hub = pfc::transport::find_transport("mpi").make_hub(options);

  HubMessage hello = next_message(*hub);
  EXPECT_EQ(hello.header.kind, MessageKind::hello);
  EXPECT_EQ(text_of(hello), "hello from p");

  // A small trace copy, which came in a batch.
  HubMessage small = next_message(*hub);
  EXPECT_EQ(small.header.kind, MessageKind::data);
  EXPECT_EQ(small.header.field, 1u);
  EXPECT_EQ(small.header.receiver, pfc::protocol::kCoupler);
  const auto small_values = ramp(100, 1.0);
  ASSERT_EQ(small.payload_bytes().size(), sizeof(double) * small_values.size());
  EXPECT_EQ(std::memcmp(small.payload_bytes().data(), small_values.data(), sizeof(double) * small_values.size()), 0);

  // A large trace copy: chunks and a checksum trailer, handed out whole.
  HubMessage large = next_message(*hub);
  EXPECT_EQ(large.header.kind, MessageKind::data);
  EXPECT_EQ(large.header.field, 2u);
  EXPECT_FALSE(large.header.flags & pfc::protocol::kFlagChecksumTrailer) << "the trailer is taken into the header";
  EXPECT_EQ(large.payload.size(), 4u) << "kept as its four 1 MiB frames";
  const auto large_values = ramp(kLargeDoubles, 0.25);
  const auto large_bytes = large.payload_bytes();
  ASSERT_EQ(large_bytes.size(), sizeof(double) * kLargeDoubles);
  EXPECT_EQ(std::memcmp(large_bytes.data(), large_values.data(), large_bytes.size()), 0);

  // A control message in chunks (checksum in the header).
  HubMessage chunked = next_message(*hub);
  EXPECT_EQ(chunked.header.kind, MessageKind::heartbeat);
  EXPECT_EQ(text_of(chunked), text_of_size(kWelcomeBytes + 1));

  // A message whose payload does not match its checksum names its sender.
  int from = -1;
  std::string what;
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  while (what.empty() && std::chrono::steady_clock::now() < deadline) {
    int p = -1;
    HubMessage m;
    try {
      if (hub->receive(100ms, p, m)) ADD_FAILURE() << "a corrupted message was handed out";
    } catch (const pfc::transport::MalformedMessage& e) {
      from = e.participant();
      what = e.what();
    }
  }
  EXPECT_EQ(from, 0);
  EXPECT_NE(what.find("checksum"), std::string::npos) << what;

  // The coupler's large welcome, then the participant's bye.
  const std::string welcome = text_of_size(kWelcomeBytes);
  hub->send(0, control(MessageKind::welcome, pfc::protocol::kCoupler, welcome), welcome.data());
  HubMessage bye = next_message(*hub);
  EXPECT_EQ(bye.header.kind, MessageKind::bye);
  hub->flush(5000ms);
}

TEST(MpiJob, Participant) {
  if (!inside_job()) GTEST_SKIP() << "runs inside the MPI job of MpiTransport.HubAndClientInAnMpmdJob";
  auto client = pfc::transport::find_transport("mpi").make_client({"p", ""});
  const std::string hello = "hello from p";
  client->send(control(MessageKind::hello, 0, hello), hello.data());

  const auto small = ramp(100, 1.0);
  client->send_data(data(1, small.size()), small.data(), {}, /*copy_to_coupler=*/true);
  const auto large = ramp(kLargeDoubles, 0.25);
  client->send_data(data(2, large.size()), large.data(), {}, /*copy_to_coupler=*/true);

  const std::string chunked = text_of_size(kWelcomeBytes + 1);
  client->send(control(MessageKind::heartbeat, 0, chunked), chunked.data());

  const std::string corrupted = "payload";
  Header bad = control(MessageKind::ack, 0, corrupted);
  bad.payload_checksum ^= 1;
  client->send(bad, corrupted.data());

  std::vector<std::byte> welcome;
  Header h;
  const auto sink = [&](const Header& header) {
    welcome.resize(header.payload_bytes);
    return welcome.data();
  };
  const auto deadline = std::chrono::steady_clock::now() + 20s;
  bool got = false;
  while (!got && std::chrono::steady_clock::now() < deadline) got = client->receive(100ms, h, sink);
  ASSERT_TRUE(got) << "no welcome from the coupler within 20 s";
  EXPECT_EQ(h.kind, MessageKind::welcome);
  EXPECT_EQ(std::string(reinterpret_cast<const char*>(welcome.data()), welcome.size()), text_of_size(kWelcomeBytes));

  client->send(control(MessageKind::bye, 0, {}), nullptr);
}

}  // namespace
