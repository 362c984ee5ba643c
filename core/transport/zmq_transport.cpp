// ZeroMQ transport: the coupler binds one ROUTER socket; each participant
// connects a DEALER whose routing id is its name. ipc:// on one host, tcp://
// across hosts. Every frame is its own ZeroMQ message (ZeroMQ delivers a
// multipart message only once all its parts arrived, which would stop the
// coupler from forwarding chunks while the rest is in flight).
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <filesystem>
#include <map>
#include <zmq.hpp>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace pfc::transport {
namespace {

using Clock = std::chrono::steady_clock;

// Zero-copy hand-over of a shared frame to ZeroMQ: the frame's owner stays alive
// until ZeroMQ's I/O thread has written the bytes.
zmq::message_t shared_message(const Frame& frame) {
  auto* keep = new std::shared_ptr<const void>(frame.owner());
  return zmq::message_t(const_cast<std::byte*>(frame.data()), frame.size(),
                        [](void*, void* hint) { delete static_cast<std::shared_ptr<const void>*>(hint); }, keep);
}

Frame frame_of(zmq::message_t&& message) {
  auto owner = std::make_shared<zmq::message_t>(std::move(message));
  const auto* data = static_cast<const std::byte*>(owner->data());
  const std::size_t size = owner->size();
  return Frame(std::shared_ptr<const void>(owner, data), data, size);
}

class ZmqHub final : public HubTransport {
 public:
  explicit ZmqHub(const HubOptions& options) : context_(1), socket_(context_, zmq::socket_type::router) {
    for (std::size_t i = 0; i < options.participants.size(); ++i) {
      index_[options.participants[i]] = static_cast<int>(i);
      names_.push_back(options.participants[i]);
    }
    socket_.set(zmq::sockopt::router_mandatory, 1);
    socket_.set(zmq::sockopt::sndhwm, 0);  // never drop: the schedule bounds what is queued
    socket_.set(zmq::sockopt::rcvhwm, 0);
    socket_.set(zmq::sockopt::linger, 2000);
    std::string address;
    if (options.config.zmq_protocol == "tcp") {
      address = fmt::format("tcp://{}:{}", options.config.tcp_host,
                            options.config.tcp_port ? std::to_string(options.config.tcp_port) : std::string("*"));
    } else {
      std::filesystem::create_directories(options.run_directory);
      address = "ipc://" + (std::filesystem::path(options.run_directory) / "coupler.ipc").string();
    }
    try {
      socket_.bind(address);
    } catch (const zmq::error_t& e) {
      throw UserError(fmt::format("transport zmq: cannot bind {}: {}; for tcp choose another transport.tcp_port "
                                  "in the case file (0 picks a free one)", address, e.what()));
    }
    endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  }

  std::string endpoint() const override { return endpoint_; }

  void send(int participant, const Frame& frame) override {
    const std::string& id = names_.at(participant);
    socket_.send(zmq::buffer(id), zmq::send_flags::sndmore);
    socket_.send(shared_message(frame), zmq::send_flags::none);
  }

  bool receive(Milliseconds timeout, int& participant, Frame& frame) override {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      const auto left = std::chrono::duration_cast<Milliseconds>(deadline - Clock::now());
      if (zmq::poll(&item, 1, std::max(left, Milliseconds(0))) == 0) return false;
      zmq::message_t id, body;
      (void)socket_.recv(id, zmq::recv_flags::none);
      if (!id.more()) continue;  // malformed: a ROUTER always sees identity + body
      (void)socket_.recv(body, zmq::recv_flags::none);
      while (body.more()) {  // a client sending multipart is not ours: drop the extra parts
        zmq::message_t extra;
        (void)socket_.recv(extra, zmq::recv_flags::none);
      }
      auto it = index_.find(id.to_string());
      if (it == index_.end()) {
        spdlog::warn("transport zmq: a program calling itself '{}' connected, but the case has no such participant; ignored",
                     id.to_string());
        continue;
      }
      participant = it->second;
      frame = frame_of(std::move(body));
      return true;
    }
  }

  void flush(Milliseconds) override {}  // ZeroMQ's linger drains the queue at close

 private:
  zmq::context_t context_;
  zmq::socket_t socket_;
  std::map<std::string, int> index_;
  std::vector<std::string> names_;  // index -> routing id
  std::string endpoint_;
};

class ZmqClient final : public ClientTransport {
 public:
  explicit ZmqClient(const ClientOptions& options) : context_(1), socket_(context_, zmq::socket_type::dealer) {
    if (options.endpoint.empty())
      throw UserError(fmt::format("participant '{}': no coupler endpoint; start it with `pfc run CASE` or set "
                                  "PFC_ENDPOINT to the coupler's address", options.participant));
    socket_.set(zmq::sockopt::routing_id, options.participant);
    socket_.set(zmq::sockopt::sndhwm, 0);
    socket_.set(zmq::sockopt::rcvhwm, 0);
    socket_.set(zmq::sockopt::linger, 10000);  // let the last data and bye leave before exit
    socket_.connect(options.endpoint);
  }

  void send(const protocol::Header& header, const void* payload) override {
    zmq::message_t head(protocol::kHeaderSize);
    protocol::encode_header(header, static_cast<std::byte*>(head.data()));
    socket_.send(head, zmq::send_flags::none);
    const auto* bytes = static_cast<const std::byte*>(payload);
    for (std::uint64_t offset = 0; offset < header.payload_bytes; offset += kChunkBytes) {
      const std::size_t n = std::min<std::uint64_t>(kChunkBytes, header.payload_bytes - offset);
      zmq::message_t chunk(bytes + offset, n);  // copies: the caller may reuse payload at once
      socket_.send(chunk, zmq::send_flags::none);
    }
  }

  bool receive(Milliseconds timeout, protocol::Header& header, const PayloadSink& sink) override {
    zmq::message_t head;
    if (!receive_one(timeout, head)) return false;
    header = protocol::decode_header(static_cast<const std::byte*>(head.data()), head.size());
    if (head.size() != protocol::kHeaderSize)
      throw protocol::DecodeError(fmt::format("header frame of {} bytes, expected {}", head.size(), protocol::kHeaderSize));
    if (header.payload_bytes == 0) return true;
    std::byte* out = sink(header);
    protocol::PayloadHasher hasher;
    for (std::uint64_t offset = 0; offset < header.payload_bytes;) {
      zmq::message_t chunk;
      if (!receive_one(Milliseconds(60000), chunk))
        throw protocol::DecodeError(fmt::format("truncated message: payload stopped after {} of {} bytes",
                                                offset, header.payload_bytes));
      if (chunk.size() > header.payload_bytes - offset)
        throw protocol::DecodeError("payload chunks longer than the header announced");
      std::memcpy(out + offset, chunk.data(), chunk.size());
      hasher.update(chunk.data(), chunk.size());
      offset += chunk.size();
    }
    protocol::verify_payload_checksum(header, hasher.digest());
    return true;
  }

 private:
  bool receive_one(Milliseconds timeout, zmq::message_t& message) {
    zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
    if (zmq::poll(&item, 1, timeout) == 0) return false;
    (void)socket_.recv(message, zmq::recv_flags::none);
    return true;
  }

  zmq::context_t context_;
  zmq::socket_t socket_;
};

std::unique_ptr<HubTransport> make_hub(const HubOptions& options) {
  return std::make_unique<ZmqHub>(options);
}
std::unique_ptr<ClientTransport> make_client(const ClientOptions& options) {
  return std::make_unique<ZmqClient>(options);
}

}  // namespace

TransportFactory zmq_transport_factory() {
  return {"zmq", "ZeroMQ: ipc:// on one host, tcp:// across hosts; participants are child processes of `pfc run`",
          &make_hub, &make_client};
}

}  // namespace pfc::transport
