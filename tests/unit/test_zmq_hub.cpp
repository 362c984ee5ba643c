// The ZeroMQ hub with a real ROUTER socket and real DEALER peers standing in
// for participants:
// - a message for a participant that is not (or no longer) connected is
//   dropped and counted, not thrown: the coupler learns why a participant went
//   from what it sent last, the process watch or its silence (a throw here once
//   ended `pfc run` with an uncaught "Host unreachable" when an advance went to
//   a participant whose error frame was still queued);
// - the hub hands out whole messages (payload in the header's frame, or in
//   chunks with a checksum trailer) and names the participant whose frames are
//   not a message.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <numeric>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "pfc/protocol/codec.hpp"
#include "pfc/transport/transport.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace {

using namespace std::chrono_literals;
using pfc::protocol::ElementType;
using pfc::protocol::Header;
using pfc::protocol::MessageKind;
using pfc::transport::HubMessage;

pfc::transport::HubOptions hub_options(const std::filesystem::path& dir) {
  pfc::transport::HubOptions o;
  o.config.type = "zmq";
  o.participants = {"a", "b"};
  o.run_directory = dir.string();
  return o;
}

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / (name + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

Header control(MessageKind kind, std::uint16_t sender, const std::string& text = {}) {
  Header h;
  h.kind = kind;
  h.sender = sender;
  if (!text.empty()) pfc::protocol::describe_payload(h, ElementType::u8, {text.size()}, text.data());
  return h;
}

// One frame as a participant's transport sends it: the header, with its payload when given.
zmq::message_t frame(const Header& h, const void* inline_payload = nullptr) {
  zmq::message_t m(pfc::protocol::kHeaderSize + (inline_payload ? h.payload_bytes : 0));
  pfc::protocol::encode_header(h, static_cast<std::byte*>(m.data()));
  if (inline_payload)
    std::memcpy(static_cast<std::byte*>(m.data()) + pfc::protocol::kHeaderSize, inline_payload, h.payload_bytes);
  return m;
}

struct Peers {
  explicit Peers(const std::string& endpoint) {
    a.set(zmq::sockopt::routing_id, "a");
    b.set(zmq::sockopt::routing_id, "b");
    a.set(zmq::sockopt::rcvtimeo, 2000);
    a.connect(endpoint);
    b.connect(endpoint);
  }
  zmq::context_t context{1};
  zmq::socket_t a{context, zmq::socket_type::dealer}, b{context, zmq::socket_type::dealer};
};

TEST(ZmqHub, MessageForAParticipantNeverConnectedIsDroppedAndCounted) {
  const auto dir = fresh_dir("pfc-zmq-hub-never");
  auto hub = pfc::transport::find_transport("zmq").make_hub(hub_options(dir));
  EXPECT_EQ(hub->messages_dropped(), 0u);
  const Header advance = control(MessageKind::advance, pfc::protocol::kCoupler);
  EXPECT_NO_THROW(hub->send(1, advance, nullptr));
  EXPECT_EQ(hub->messages_dropped(), 1u);
  hub.reset();
  std::filesystem::remove_all(dir);
}

TEST(ZmqHub, MessageForAParticipantThatLeftIsDroppedAndOthersStillGetTheirs) {
  const auto dir = fresh_dir("pfc-zmq-hub-left");
  auto hub = pfc::transport::find_transport("zmq").make_hub(hub_options(dir));
  Peers peers(hub->endpoint());
  const std::string hello = "hello";
  peers.a.send(frame(control(MessageKind::hello, 0, hello), hello.data()), zmq::send_flags::none);
  peers.b.send(frame(control(MessageKind::hello, 1, hello), hello.data()), zmq::send_flags::none);
  std::vector<int> from;
  for (int i = 0; i < 2; ++i) {
    int p = -1;
    HubMessage m;
    if (hub->receive(2000ms, p, m)) from.push_back(p);
  }
  ASSERT_EQ(from.size(), 2u);
  peers.b.close();  // b leaves; the hub's router notices the disconnect soon after
  // Until it has noticed, a message goes into b's closing connection; from then
  // on it is dropped. Observed as the hub's count, within a bounded time.
  const Header advance = control(MessageKind::advance, pfc::protocol::kCoupler);
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (hub->messages_dropped() == 0 && std::chrono::steady_clock::now() < deadline) {
    ASSERT_NO_THROW(hub->send(1, advance, nullptr));
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(hub->messages_dropped(), 1u) << "the message for b, who left, was never dropped";
  const Header bye = control(MessageKind::bye, pfc::protocol::kCoupler, "to a");
  ASSERT_NO_THROW(hub->send(0, bye, "to a"));
  EXPECT_EQ(hub->messages_dropped(), 1u) << "a is connected: its message must not be dropped";
  zmq::message_t m;
  ASSERT_TRUE(peers.a.recv(m, zmq::recv_flags::none));
  const Header got = pfc::protocol::decode_header(static_cast<const std::byte*>(m.data()), pfc::protocol::kHeaderSize);
  EXPECT_EQ(got.kind, MessageKind::bye);
  EXPECT_EQ(std::string(static_cast<const char*>(m.data()) + pfc::protocol::kHeaderSize, 4), "to a");
  peers.a.close();
  hub.reset();
  std::filesystem::remove_all(dir);
}

TEST(ZmqHub, HandsOutAChunkedMessageWithItsTrailerWhole) {
  const auto dir = fresh_dir("pfc-zmq-hub-chunks");
  auto hub = pfc::transport::find_transport("zmq").make_hub(hub_options(dir));
  Peers peers(hub->endpoint());
  std::vector<double> values(300000);  // 2.4 MB: three chunks
  std::iota(values.begin(), values.end(), 0.5);
  Header h;
  h.kind = MessageKind::data;
  h.sender = 1;
  h.field = 0;
  pfc::protocol::describe_shape(h, ElementType::f64, {values.size()});
  pfc::protocol::checksum_in_trailer(h);
  peers.b.send(frame(h), zmq::send_flags::none);
  const auto* bytes = reinterpret_cast<const std::byte*>(values.data());
  for (std::uint64_t off = 0; off < h.payload_bytes; off += pfc::transport::kChunkBytes)
    peers.b.send(
        zmq::message_t(bytes + off, std::min<std::uint64_t>(pfc::transport::kChunkBytes, h.payload_bytes - off)),
        zmq::send_flags::none);
  std::byte trailer[pfc::protocol::kTrailerSize];
  pfc::protocol::encode_trailer(pfc::protocol::checksum(values.data(), h.payload_bytes), trailer);
  peers.b.send(zmq::message_t(trailer, sizeof trailer), zmq::send_flags::none);

  int p = -1;
  HubMessage m;
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  bool got = false;
  while (!got && std::chrono::steady_clock::now() < deadline) got = hub->receive(100ms, p, m);
  ASSERT_TRUE(got);
  EXPECT_EQ(p, 1);
  EXPECT_EQ(m.header.kind, MessageKind::data);
  EXPECT_FALSE(m.header.flags & pfc::protocol::kFlagChecksumTrailer) << "the trailer is taken into the header";
  EXPECT_EQ(m.payload.size(), 3u);
  const auto payload = m.payload_bytes();
  ASSERT_EQ(payload.size(), h.payload_bytes);
  EXPECT_EQ(std::memcmp(payload.data(), values.data(), payload.size()), 0);
  hub.reset();
  std::filesystem::remove_all(dir);
}

// Receives until a message or a MalformedMessage; returns the participant it names (-1: none).
int malformed_from(pfc::transport::HubTransport& hub, std::string& what) {
  const auto deadline = std::chrono::steady_clock::now() + 5s;
  while (std::chrono::steady_clock::now() < deadline) {
    int p = -1;
    HubMessage m;
    try {
      if (hub.receive(100ms, p, m)) return -1;
    } catch (const pfc::transport::MalformedMessage& e) {
      what = e.what();
      return e.participant();
    }
  }
  return -1;
}

TEST(ZmqHub, NamesTheParticipantWhoseFramesAreNotAMessage) {
  const auto dir = fresh_dir("pfc-zmq-hub-malformed");
  auto hub = pfc::transport::find_transport("zmq").make_hub(hub_options(dir));
  Peers peers(hub->endpoint());
  std::string what;

  peers.b.send(zmq::buffer(std::string("not a header")), zmq::send_flags::none);
  EXPECT_EQ(malformed_from(*hub, what), 1);
  EXPECT_NE(what.find("header frame of 12 bytes"), std::string::npos) << what;

  Header ack = control(MessageKind::ack, 0, "payload");
  ack.payload_checksum ^= 1;  // corrupted on the way
  peers.a.send(frame(ack, "payload"), zmq::send_flags::none);
  EXPECT_EQ(malformed_from(*hub, what), 0);
  EXPECT_NE(what.find("checksum"), std::string::npos) << what;
  hub.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
