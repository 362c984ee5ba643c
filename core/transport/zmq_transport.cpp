// ZeroMQ transport: the coupler binds one ROUTER socket; each participant
// connects a DEALER whose routing id is its name. Each participant also binds a
// ROUTER inbox for the data of its peers (direct data paths,
// docs/architecture.md), who connect a DEALER to it. ipc:// on one host, tcp://
// across hosts. Every frame is its own ZeroMQ message (ZeroMQ delivers a
// multipart message only once all its parts arrived, so the receiver could not
// check and place chunks while the rest is in flight; docs/benchmarks.md, section "Why the transports are built as they
// are").
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <zmq.hpp>

#include "hub_frames.hpp"
#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/transport/buffer_pool.hpp"
#include "pfc/transport/message_assembler.hpp"
#include "pfc/transport/transport_registry.hpp"
#include "pfc/transport/zmq_settings.hpp"

namespace pfc::transport {
namespace {

using Clock = std::chrono::steady_clock;

// Zero-copy hand-over of a shared frame to ZeroMQ: the frame's owner stays alive
// until ZeroMQ's I/O thread has written the bytes.
zmq::message_t shared_message(const Frame& frame) {
  auto* keep = new std::shared_ptr<const void>(frame.owner());
  return zmq::message_t(
      const_cast<std::byte*>(frame.data()), frame.size(),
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
  explicit ZmqHub(const HubOptions& options)
      : context_(1),
        socket_(context_, zmq::socket_type::router),
        assembler_(MessageAssembler::keeping_frames(options.participants.size())) {
    for (std::size_t i = 0; i < options.participants.size(); ++i) {
      index_[options.participants[i]] = static_cast<int>(i);
      names_.push_back(options.participants[i]);
    }
    socket_.set(zmq::sockopt::router_mandatory, 1);
    socket_.set(zmq::sockopt::sndhwm, 0);  // never drop: the schedule bounds what is queued
    socket_.set(zmq::sockopt::rcvhwm, 0);
    socket_.set(zmq::sockopt::linger, 2000);
    std::string address;
    const ZmqSettings& settings = settings_of<ZmqSettings>(options.config);
    if (settings.protocol == "tcp") {
      address = fmt::format("tcp://{}:{}", settings.tcp_host,
                            settings.tcp_port ? std::to_string(settings.tcp_port) : std::string("*"));
    } else {
      std::filesystem::create_directories(options.run_directory);
      address = "ipc://" + (std::filesystem::path(options.run_directory) / "coupler.ipc").string();
    }
    try {
      socket_.bind(address);
    } catch (const zmq::error_t& e) {
      throw UserError(
          fmt::format("transport zmq: cannot bind {}: {}; for tcp choose another transport.tcp_port "
                      "in the case file (0 picks a free one)",
                      address, e.what()));
    }
    endpoint_ = socket_.get(zmq::sockopt::last_endpoint);
  }

  std::string endpoint() const override { return endpoint_; }

  // A participant that is gone (or not yet connected) cannot be sent to: the
  // message is dropped (and counted). Why it went, the coupler learns from what
  // it sent last (an error, its bye), from the process watch or from its
  // silence; throwing here instead ended `pfc run` with an uncaught "Host
  // unreachable" when the coupler sent an advance to a participant whose error
  // frame was still queued.
  void send(int participant, const protocol::Header& header, const void* payload) override {
    const std::string& id = names_.at(participant);
    for (const Frame& frame : frames_of_message(header, payload)) {
      try {
        socket_.send(zmq::buffer(id), zmq::send_flags::sndmore);
      } catch (const zmq::error_t& e) {
        if (e.num() != EHOSTUNREACH) throw;
        ++dropped_;  // router_mandatory: no such peer now; nothing was queued
        return;
      }
      socket_.send(shared_message(frame), zmq::send_flags::none);
    }
  }

  std::uint64_t messages_dropped() const override { return dropped_; }

  // Woken by each frame: the participants batch their acks (at most one batch
  // per ms while busy), and a trace copy's chunks are taken as they come (a
  // coupler polling every 0.5-1 ms would read a large copy one socket buffer
  // per sleep).
  bool receive(Milliseconds timeout, int& participant, HubMessage& message) override {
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
        spdlog::warn(
            "transport zmq: a program calling itself '{}' connected, but the case has no such participant; ignored",
            id.to_string());
        continue;
      }
      try {
        if (assembler_.arrived(static_cast<std::size_t>(it->second), frame_of(std::move(body)), message)) {
          participant = it->second;
          return true;
        }
      } catch (const protocol::DecodeError& e) {
        throw MalformedMessage(it->second, e.what());
      }
    }
  }

  void flush(Milliseconds) override {}  // ZeroMQ's linger drains the queue at close

 private:
  zmq::context_t context_;
  zmq::socket_t socket_;
  std::map<std::string, int> index_;
  std::vector<std::string> names_;  // index -> routing id
  std::string endpoint_;
  MessageAssembler assembler_;
  std::uint64_t dropped_ = 0;
};

// Where this participant's inbox listens, next to the coupler's socket: the same
// folder for ipc (one socket file per participant), the same host with a port
// picked by the OS for tcp.
std::string inbox_address(const std::string& coupler_endpoint, const std::string& participant) {
  if (coupler_endpoint.rfind("ipc://", 0) == 0) {
    const std::filesystem::path socket(coupler_endpoint.substr(6));
    return "ipc://" + (socket.parent_path() / (participant + ".ipc")).string();
  }
  if (coupler_endpoint.rfind("tcp://", 0) == 0) {
    const std::string rest = coupler_endpoint.substr(6);
    const auto colon = rest.rfind(':');
    return "tcp://" + (colon == std::string::npos ? rest : rest.substr(0, colon)) + ":*";
  }
  throw UserError(fmt::format("participant '{}': coupler endpoint '{}' is neither ipc:// nor tcp://", participant,
                              coupler_endpoint));
}

// Every chunk a participant sends is copied once into a pooled buffer, which is
// then handed to ZeroMQ without further copies, to each consumer and (for the
// trace) to the coupler: ZeroMQ frees the buffer, back into the pool, once the
// last of them has left.
class PooledChunk {
 public:
  PooledChunk(const std::byte* data, std::size_t size) : buffer_(chunk_pool().take()), size_(size) {
    PFC_ASSERT(size <= chunk_pool().block_bytes(), "chunk of {} bytes, pool blocks of {}", size,
               chunk_pool().block_bytes());
    std::memcpy(buffer_.get(), data, size);
  }
  zmq::message_t message() const {
    return shared_message(Frame(std::shared_ptr<const void>(buffer_, buffer_.get()), buffer_.get(), size_));
  }
  const std::byte* data() const { return buffer_.get(); }
  std::size_t size() const { return size_; }

 private:
  std::shared_ptr<std::byte> buffer_;
  std::size_t size_;
};

// A participant: a DEALER to the coupler (routing id = its name), a ROUTER inbox
// that its peers' DEALERs connect to, and one DEALER per consumer it sends to.
class ZmqClient final : public ClientTransport {
 public:
  explicit ZmqClient(const ClientOptions& options)
      : name_(options.participant),
        context_(1),
        coupler_(context_, zmq::socket_type::dealer),
        inbox_(context_, zmq::socket_type::router),
        assembler_({protocol::kCoupler}) {
    if (options.endpoint.empty())
      throw UserError(
          fmt::format("participant '{}': no coupler endpoint; start it with `pfc run CASE` or set "
                      "PFC_ENDPOINT to the coupler's address",
                      options.participant));
    configure(coupler_);
    coupler_.set(zmq::sockopt::routing_id, options.participant);
    coupler_.connect(options.endpoint);
    inbox_.set(zmq::sockopt::rcvhwm, 0);
    inbox_.set(zmq::sockopt::linger, 0);
    const std::string address = inbox_address(options.endpoint, options.participant);
    try {
      inbox_.bind(address);
    } catch (const zmq::error_t& e) {
      throw UserError(
          fmt::format("participant '{}': cannot bind its data socket {}: {}", options.participant, address, e.what()));
    }
    data_endpoint_ = inbox_.get(zmq::sockopt::last_endpoint);
  }

  // A participant's transport goes away after the bye exchange (or when the run
  // failed). By then every consumer has acknowledged every window it needed, so a
  // peer socket can only still hold data for a window past the end (a lag-1 field
  // of the last window), which nobody reads and whose consumer may have exited:
  // without linger 0 the process would wait out the 10 s linger at exit and be
  // stopped by `pfc run` (seen as exit code 143 after the run). The coupler socket
  // keeps its linger so that the last bye or error still leaves.
  ~ZmqClient() override {
    for (auto& entry : peer_sockets_)
      if (entry.second) entry.second->set(zmq::sockopt::linger, 0);
  }

  std::string data_endpoint() const override { return data_endpoint_; }

  void connect_peers(std::uint16_t self, const std::vector<PeerAddress>& peers) override {
    PFC_ASSERT(peer_index_.empty(), "participant '{}': connect_peers called twice", name_);
    peers_ = peers;
    std::vector<std::uint16_t> senders;
    for (std::size_t i = 0; i < peers.size(); ++i) {
      peer_index_[peers[i].name] = i;
      senders.push_back(static_cast<std::uint16_t>(i));
    }
    senders.push_back(protocol::kCoupler);
    coupler_source_ = peers.size();
    assembler_ = MessageAssembler(senders);
    self_ = self;
  }

  void send(const protocol::Header& header, const void* payload) override {
    if (header.payload_bytes <= kInlineBytes) {
      coupler_.send(inline_message(header, payload), zmq::send_flags::none);
      return;
    }
    send_header(coupler_, header);
    const auto* bytes = static_cast<const std::byte*>(payload);
    for (std::uint64_t offset = 0; offset < header.payload_bytes; offset += kChunkBytes) {
      const PooledChunk chunk(bytes + offset, std::min<std::uint64_t>(kChunkBytes, header.payload_bytes - offset));
      coupler_.send(chunk.message(), zmq::send_flags::none);
    }
  }

  void send_data(const protocol::Header& header_in, const void* payload, const std::vector<int>& consumers,
                 bool copy_to_coupler) override {
    protocol::Header header = header_in;
    if (header.payload_bytes <= kInlineBytes) {
      protocol::checksum_in_header(header, payload);
      for (int c : consumers) {
        protocol::Header h = header;
        h.receiver = static_cast<std::uint16_t>(c);
        peer(c).send(inline_message(h, payload), zmq::send_flags::none);
      }
      if (copy_to_coupler) {
        protocol::Header h = header;
        h.receiver = protocol::kCoupler;
        coupler_.send(inline_message(h, payload), zmq::send_flags::none);
      }
      return;
    }
    // Chunks, then the checksum trailer: each chunk is hashed right after its
    // copy into the pooled buffer, while it is in cache (no second pass over
    // the payload before the header can go).
    protocol::checksum_in_trailer(header);
    std::vector<zmq::socket_t*> to;
    for (int c : consumers) {
      protocol::Header h = header;
      h.receiver = static_cast<std::uint16_t>(c);
      to.push_back(&peer(c));
      send_header(*to.back(), h);
    }
    if (copy_to_coupler) {
      protocol::Header h = header;
      h.receiver = protocol::kCoupler;
      to.push_back(&coupler_);
      send_header(coupler_, h);
    }
    const auto* bytes = static_cast<const std::byte*>(payload);
    protocol::PayloadHasher hasher;
    for (std::uint64_t offset = 0; offset < header.payload_bytes; offset += kChunkBytes) {
      const PooledChunk chunk(bytes + offset, std::min<std::uint64_t>(kChunkBytes, header.payload_bytes - offset));
      hasher.update(chunk.data(), chunk.size());
      for (zmq::socket_t* s : to) s->send(chunk.message(), zmq::send_flags::none);
    }
    std::byte trailer[protocol::kTrailerSize];
    protocol::encode_trailer(hasher.digest(), trailer);
    for (zmq::socket_t* s : to) s->send(zmq::message_t(trailer, sizeof trailer), zmq::send_flags::none);
  }

  bool receive(Milliseconds timeout, protocol::Header& header, const PayloadSink& sink) override {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      if (take_available(sink, header)) return true;
      const auto left = deadline - Clock::now();
      if (left <= Clock::duration::zero()) return false;
      zmq::pollitem_t items[2] = {{coupler_.handle(), 0, ZMQ_POLLIN, 0}, {inbox_.handle(), 0, ZMQ_POLLIN, 0}};
      zmq::poll(items, self_ >= 0 ? 2 : 1, std::chrono::ceil<Milliseconds>(left));
    }
  }

 private:
  static void configure(zmq::socket_t& s) {
    s.set(zmq::sockopt::sndhwm, 0);  // never drop: the schedule bounds what is queued
    s.set(zmq::sockopt::rcvhwm, 0);
    s.set(zmq::sockopt::linger, 10000);  // let the last data and bye leave before exit
  }

  // Header and payload in one frame (payloads up to kInlineBytes).
  static zmq::message_t inline_message(const protocol::Header& header, const void* payload) {
    zmq::message_t m(protocol::kHeaderSize + header.payload_bytes);
    auto* out = static_cast<std::byte*>(m.data());
    protocol::encode_header(header, out);
    if (header.payload_bytes) std::memcpy(out + protocol::kHeaderSize, payload, header.payload_bytes);
    return m;
  }

  static void send_header(zmq::socket_t& s, const protocol::Header& header) {
    zmq::message_t head(protocol::kHeaderSize);
    protocol::encode_header(header, static_cast<std::byte*>(head.data()));
    s.send(head, zmq::send_flags::none);
  }

  zmq::socket_t& peer(int index) {
    PFC_ASSERT(index >= 0 && static_cast<std::size_t>(index) < peers_.size() && index != self_,
               "participant '{}': no peer {} of {}", name_, index, peers_.size());
    auto& socket = peer_sockets_[index];
    if (!socket) {
      socket = std::make_unique<zmq::socket_t>(context_, zmq::socket_type::dealer);
      configure(*socket);
      socket->set(zmq::sockopt::routing_id, name_);
      socket->connect(peers_[index].endpoint);
    }
    return *socket;
  }

  // Feeds every frame that is already here to the assembler; true as soon as one
  // completes a message.
  bool take_available(const PayloadSink& sink, protocol::Header& header) {
    for (;;) {
      bool got = false;
      zmq::message_t frame;
      if (coupler_.recv(frame, zmq::recv_flags::dontwait)) {
        got = true;
        if (feed(coupler_source_, frame, sink, header)) return true;
      }
      // Peers' data waits in the socket until the welcome said who they are.
      zmq::message_t id;
      if (self_ >= 0 && inbox_.recv(id, zmq::recv_flags::dontwait)) {
        got = true;
        zmq::message_t body;
        if (!id.more()) continue;  // malformed: a ROUTER always sees identity + body
        (void)inbox_.recv(body, zmq::recv_flags::none);
        auto it = peer_index_.find(id.to_string());
        if (it == peer_index_.end()) {
          spdlog::warn("participant '{}': data from '{}', which is not a participant of the case; ignored", name_,
                       id.to_string());
          continue;
        }
        if (feed(it->second, body, sink, header)) return true;
      }
      if (!got) return false;
    }
  }

  bool feed(std::size_t source, const zmq::message_t& frame, const PayloadSink& sink, protocol::Header& header) {
    std::byte* to = assembler_.place(source, frame.size());
    std::memcpy(to, frame.data(), frame.size());
    return assembler_.arrived(source, frame.size(), sink, header);
  }

  std::string name_;
  zmq::context_t context_;
  zmq::socket_t coupler_;
  zmq::socket_t inbox_;
  std::map<int, std::unique_ptr<zmq::socket_t>> peer_sockets_;
  std::vector<PeerAddress> peers_;
  std::map<std::string, std::size_t> peer_index_;  // routing id (name) -> participant index
  std::size_t coupler_source_ = 0;                 // the coupler's source index in assembler_
  int self_ = -1;
  MessageAssembler assembler_;
  std::string data_endpoint_;
};

std::unique_ptr<ClientTransport> make_client(const ClientOptions& options) {
  return std::make_unique<ZmqClient>(options);
}

std::shared_ptr<const TransportSettings> read_settings(TransportSection& keys) {
  auto settings = std::make_shared<ZmqSettings>();
  if (auto v = keys.choice("zmq_protocol", {"ipc", "tcp"}, "zmq protocol (ipc: one host, tcp: several hosts)"))
    settings->protocol = *v;
  if (auto v = keys.text("tcp_host", "a host name or IP address, e.g. 127.0.0.1")) settings->tcp_host = *v;
  if (auto v = keys.integer("tcp_port", 0, 65535, "a TCP port, 0 (pick a free one) to 65535"))
    settings->tcp_port = static_cast<int>(*v);
  return settings;
}

}  // namespace

int launch_zmq(const LaunchRequest& request);  // zmq_launch.cpp

std::unique_ptr<HubTransport> make_zmq_hub(const HubOptions& options) { return std::make_unique<ZmqHub>(options); }

TransportFactory zmq_transport_factory() {
  return {"zmq",
          "ZeroMQ: ipc:// on one host, tcp:// across hosts; participants are child processes of `pfc run`",
          &make_zmq_hub,
          &make_client,
          {"zmq_protocol", "tcp_host", "tcp_port"},
          &read_settings,
          &launch_zmq};
}

}  // namespace pfc::transport
