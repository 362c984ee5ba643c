#include "pfc/client/participant.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>

#include "pfc/core/case_config.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace pfc::client {
namespace {
using protocol::Header;
using protocol::MessageKind;
using Clock = std::chrono::steady_clock;

std::string env(const char* name, const std::string& fallback = {}) {
  const char* v = std::getenv(name);
  return v ? std::string(v) : fallback;
}

std::string text_of(const std::vector<std::byte>& bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}
}  // namespace

ConnectOptions ConnectOptions::from_environment() {
  ConnectOptions o;
  o.participant = env("PFC_PARTICIPANT");
  o.transport = env("PFC_TRANSPORT", "zmq");
  o.endpoint = env("PFC_ENDPOINT");
  o.case_file = env("PFC_CASE");
  if (const auto t = env("PFC_TIMEOUT"); !t.empty())
    o.timeout = std::chrono::milliseconds(static_cast<long long>(std::stod(t) * 1000));
  if (o.participant.empty())
    throw UserError("PFC_PARTICIPANT is not set: start participants with `pfc run CASE`, or set PFC_PARTICIPANT, "
                    "PFC_TRANSPORT, PFC_ENDPOINT and PFC_CASE by hand");
  return o;
}

Participant::Participant(std::string role, std::vector<std::string> offers, std::vector<std::string> needs,
                         ConnectOptions options)
    : options_(std::move(options)) {
  const auto& factory = transport::find_transport(options_.transport);
  transport_ = factory.make_client({options_.participant, options_.endpoint});

  protocol::Hello hello;
  hello.name = options_.participant;
  hello.role = std::move(role);
  hello.protocol_version = protocol::kVersion;
  hello.offers = std::move(offers);
  hello.needs = std::move(needs);
  hello.case_hash = options_.case_file.empty() ? std::string() : hash_file(options_.case_file);
  hello.pid = ::getpid();
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  hello.host = host;
  send_control(MessageKind::hello, protocol::encode_hello(hello));

  // The coupler answers once every participant has said hello: wait as long as it may take.
  Header h;
  std::vector<std::byte> payload;
  auto sink = [&](const Header& header) {
    payload.resize(header.payload_bytes);
    return payload.data();
  };
  while (!transport_->receive(std::chrono::milliseconds(1000), h, sink)) {
    if (::getppid() == 1) throw UserError(fmt::format("participant '{}': the coupler went away during connect", name()));
  }
  if (h.kind == MessageKind::error)
    throw UserError(fmt::format("participant '{}' refused by the coupler: {}", name(), text_of(payload)));
  if (h.kind != MessageKind::welcome)
    throw UserError(fmt::format("participant '{}': expected welcome from the coupler, got {}", name(),
                                protocol::to_string(h.kind)));
  welcome_ = protocol::decode_welcome(text_of(payload));
  for (const auto& f : welcome_.fields) field_ids_[f.name] = f.id;
  last_sent_ = Clock::now();
}

Participant::~Participant() = default;

std::uint32_t Participant::field_id(const std::string& name) const {
  auto it = field_ids_.find(name);
  if (it == field_ids_.end())
    throw UserError(fmt::format("participant '{}': field '{}' is not in the case file", options_.participant, name));
  return it->second;
}

void Participant::send_control(MessageKind kind, const std::string& text) {
  Header h;
  h.kind = kind;
  h.sender = welcome_.participant_index;
  h.receiver = protocol::kCoupler;
  h.sync_point = in_window_ ? current_.index : protocol::kNoSyncPoint;
  h.time = current_.time;
  if (!text.empty()) protocol::describe_payload(h, protocol::ElementType::u8, {text.size()}, text.data());
  transport_->send(h, text.data());
  last_sent_ = Clock::now();
}

bool Participant::next_window(Window& w) {
  if (finished_) return false;
  if (in_window_) finish_window();
  for (;;) {
    Header h;
    std::vector<std::byte> control;
    auto sink = [&](const Header& header) -> std::byte* {
      if (header.kind == MessageKind::data) {
        Inbox& box = inbox_[header.field];
        box.bytes.resize(header.payload_bytes);
        return box.bytes.data();
      }
      control.resize(header.payload_bytes);
      return control.data();
    };
    // Waiting for others to compute may take long; the coupler's own timeouts end
    // the run if one of them hangs, and a dead coupler is seen as a new parent.
    if (!transport_->receive(std::chrono::milliseconds(1000), h, sink)) {
      if (::getppid() == 1) throw UserError(fmt::format("participant '{}': the coupler went away", name()));
      continue;
    }
    switch (h.kind) {
      case MessageKind::data: {
        Inbox& box = inbox_[h.field];
        box.header = h;
        box.valid = true;
        break;
      }
      case MessageKind::advance:
        current_ = Window{h.sync_point, h.time, welcome_.window, welcome_.substeps};
        in_window_ = true;
        w = current_;
        return true;
      case MessageKind::bye:
        finished_ = true;
        send_control(MessageKind::bye);
        return false;
      case MessageKind::error:
        finished_ = true;
        throw UserError(fmt::format("participant '{}': the coupler stopped the run: {}", name(), text_of(control)));
      default:
        throw UserError(fmt::format("participant '{}': unexpected {} message from the coupler", name(),
                                    protocol::to_string(h.kind)));
    }
  }
}

bool Participant::has(const std::string& field) const {
  auto it = inbox_.find(field_id(field));
  return it != inbox_.end() && it->second.valid;
}

FieldView Participant::read(const std::string& field) const {
  auto it = inbox_.find(field_id(field));
  if (it == inbox_.end() || !it->second.valid)
    throw UserError(fmt::format("participant '{}': field '{}' has not been received yet (window {})", name(), field,
                                current_.index));
  return FieldView{&it->second.header, it->second.bytes.data()};
}

void Participant::write(const std::string& field, const double* data, std::uint64_t count) {
  write(field, protocol::ElementType::f64, {count}, data);
}

void Participant::write(const std::string& field, protocol::ElementType type, const std::vector<std::uint64_t>& shape,
                        const void* data) {
  if (!in_window_)
    throw UserError(fmt::format("participant '{}': write('{}') outside a window; call next_window() first", name(), field));
  Header h;
  h.kind = MessageKind::data;
  h.sender = welcome_.participant_index;
  h.receiver = protocol::kCoupler;
  h.field = field_id(field);
  h.sync_point = current_.index;
  h.time = current_.time;
  protocol::describe_payload(h, type, shape, data);
  transport_->send(h, data);
  last_sent_ = Clock::now();
}

void Participant::heartbeat() {
  // A quarter of the coupler's silence timeout leaves room for a slow step.
  if (Clock::now() - last_sent_ < options_.timeout / 4) return;
  send_control(MessageKind::heartbeat);
}

void Participant::finish_window() {
  if (!in_window_) return;
  send_control(MessageKind::ack);
  in_window_ = false;
}

void Participant::fail(const std::string& message) {
  send_control(MessageKind::error, message);
  finished_ = true;
}

}  // namespace pfc::client
