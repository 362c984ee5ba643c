// The ZeroMQ hub with a real ROUTER socket: a frame for a participant that is
// not (or no longer) connected is dropped, not thrown. The coupler learns why a
// participant went from what it sent last, the process watch or its silence;
// a throw here once ended `pfc run` with an uncaught "Host unreachable" when
// an advance went to a participant whose error frame was still queued.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>
#include <zmq.hpp>

#include "pfc/transport/transport.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace {

using namespace std::chrono_literals;
using pfc::transport::Frame;

pfc::transport::HubOptions hub_options(const std::filesystem::path& dir) {
  pfc::transport::HubOptions o;
  o.config.type = "zmq";
  o.config.zmq_protocol = "ipc";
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

TEST(ZmqHub, FrameForAParticipantNeverConnectedIsDropped) {
  const auto dir = fresh_dir("pfc-zmq-hub-never");
  auto hub = pfc::transport::find_transport("zmq").make_hub(hub_options(dir));
  const char text[] = "advance";
  EXPECT_NO_THROW(hub->send(1, Frame::copy_of(text, sizeof text)));
  hub.reset();
  std::filesystem::remove_all(dir);
}

TEST(ZmqHub, FrameForAParticipantThatLeftIsDroppedAndOthersStillGetTheirs) {
  const auto dir = fresh_dir("pfc-zmq-hub-left");
  auto hub = pfc::transport::find_transport("zmq").make_hub(hub_options(dir));
  zmq::context_t context(1);
  zmq::socket_t a(context, zmq::socket_type::dealer), b(context, zmq::socket_type::dealer);
  a.set(zmq::sockopt::routing_id, "a");
  b.set(zmq::sockopt::routing_id, "b");
  a.connect(hub->endpoint());
  b.connect(hub->endpoint());
  const char hello[] = "hello";
  a.send(zmq::buffer(hello, sizeof hello));
  b.send(zmq::buffer(hello, sizeof hello));
  int from = -1, got = 0;
  Frame frame;
  for (int i = 0; i < 2; ++i)
    if (hub->receive(std::chrono::milliseconds(2000), from, frame)) ++got;
  ASSERT_EQ(got, 2);
  b.close();  // b leaves; the hub's router notices the disconnect
  std::this_thread::sleep_for(200ms);
  const char text[] = "advance";
  EXPECT_NO_THROW(hub->send(1, Frame::copy_of(text, sizeof text)));
  EXPECT_NO_THROW(hub->send(0, Frame::copy_of(text, sizeof text)));
  zmq::message_t m;
  a.set(zmq::sockopt::rcvtimeo, 2000);
  ASSERT_TRUE(a.recv(m, zmq::recv_flags::none));
  EXPECT_EQ(m.to_string(), std::string(text, sizeof text));
  a.close();
  hub.reset();
  std::filesystem::remove_all(dir);
}

}  // namespace
