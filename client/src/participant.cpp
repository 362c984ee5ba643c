#include "pfc/client/participant.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "pfc/core/assert.hpp"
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

// Acks go to the coupler in batches at most this often: each sending wakes the
// coupler (and its I/O thread), which on two cores delays the peers exchanging
// data. A participant that is about to wait, or whose next window needs the
// coupler, sends its pending acks at once.
constexpr auto kAckInterval = std::chrono::milliseconds(1);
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
    throw UserError(
        "PFC_PARTICIPANT is not set: start participants with `pfc run CASE`, or set PFC_PARTICIPANT, "
        "PFC_TRANSPORT, PFC_ENDPOINT and PFC_CASE by hand");
  return o;
}

Participant::Participant(std::string role, std::vector<std::string> offers, std::vector<std::string> needs,
                         ConnectOptions options)
    : options_(std::move(options)) {
  const auto& factory = transport::find_transport(options_.transport);
  transport_ = factory.make_client({options_.participant, options_.endpoint});
  sink_ = [this](const Header& header) { return place(header); };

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
  hello.data_endpoint = transport_->data_endpoint();
  send_control(MessageKind::hello, protocol::encode_hello(hello));

  // The coupler answers once every participant has said hello: wait as long as it may take.
  // Until the welcome this participant has no index in the run, under which
  // the coupler would take a report: a malformed message here is not reported
  // (the coupler sees the process end).
  failure_reported_ = true;
  Header h;
  while (!receive(std::chrono::milliseconds(1000), h, /*connecting=*/true)) {
    if (::getppid() == 1)
      throw RunStopped(fmt::format("participant '{}': the coupler went away during connect", name()));
  }
  if (h.kind == MessageKind::error)
    throw RunStopped(
        fmt::format("participant '{}': the coupler ended the run at connect: {}", name(), text_of(control_)));
  if (h.kind != MessageKind::welcome)
    throw UserError(fmt::format("participant '{}': expected welcome from the coupler, got {}", name(),
                                protocol::to_string(h.kind)));
  try {
    welcome_ = protocol::decode_welcome(text_of(control_));
  } catch (const protocol::DecodeError& e) {
    throw MalformedMessage(fmt::format("participant '{}': the coupler's welcome is malformed: {}", name(), e.what()));
  }
  failure_reported_ = false;
  for (const auto& f : welcome_.fields) field_ids_[f.name] = f.id;
  written_.assign(welcome_.fields.size(), -1);
  std::vector<transport::PeerAddress> peers;
  for (const auto& p : welcome_.peers) peers.push_back({p.name, p.data_endpoint});
  transport_->connect_peers(welcome_.participant_index, peers);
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
  if (kind != MessageKind::ack) send_pending_ack();  // the coupler sees them in order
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

// Where a message's payload goes. Data: a slot of its (field, window), in a
// reused buffer; anything else (from the coupler): control_.
std::byte* Participant::place(const Header& header) {
  if (header.kind != MessageKind::data) {
    control_.resize(header.payload_bytes);
    return control_.data();
  }
  const bool needed = std::any_of(welcome_.inputs.begin(), welcome_.inputs.end(),
                                  [&](const auto& in) { return in.field == header.field && in.from == header.sender; });
  if (!needed)
    throw UserError(
        fmt::format("participant '{}': received field id {} from participant {}, which the schedule does "
                    "not send it; are all participants started from the same case file?",
                    name(), header.field, header.sender));
  Slot& slot = arrivals_[{header.field, header.sync_point}];
  if (slot.bytes.capacity() < header.payload_bytes && !spare_buffers_.empty()) {
    slot.bytes.swap(spare_buffers_.back());
    spare_buffers_.pop_back();
  }
  slot.bytes.resize(header.payload_bytes);
  slot.complete = false;
  return slot.bytes.data();
}

bool Participant::receive(std::chrono::milliseconds timeout, Header& header, bool connecting) {
  try {
    return transport_->receive(timeout, header, sink_);
  } catch (const protocol::DecodeError& e) {
    // The run cannot go on without that message: stop it as any other failure,
    // with the coupler told why (the transport's state of that sender is lost).
    const std::string message = fmt::format(
        "participant '{}' received a malformed message while waiting for {}: {}; the run cannot go on (a bug of "
        "pfc, or a program that is not a participant of this run writing to its sockets)",
        name(), connecting ? std::string("the coupler's welcome") : fmt::format("window {}", next_index_), e.what());
    try {
      fail(message);
    } catch (const std::exception& again) {
      std::fprintf(stderr, "participant '%s': could not report this to the coupler: %s\n", name().c_str(),
                   again.what());
    }
    throw MalformedMessage(message);
  }
}

void Participant::receive_one() {
  Header h;
  // A short wait first: when nothing comes, this participant waits for others,
  // and its pending ack goes out before the longer wait.
  if (!pending_acks_.empty()) {
    if (receive(kAckInterval, h, false)) {
      handle(h);
      return;
    }
    send_pending_ack();
  }
  // Waiting for others to compute may take long; the coupler's own timeouts end
  // the run if one of them hangs (and tell everyone), and a dead coupler is seen
  // as a new parent.
  while (!receive(std::chrono::milliseconds(1000), h, false)) {
    if (::getppid() == 1) throw RunStopped(fmt::format("participant '{}': the coupler went away", name()));
  }
  handle(h);
}

void Participant::handle(const Header& h) {
  switch (h.kind) {
    case MessageKind::data: {
      Slot& slot = arrivals_[{h.field, h.sync_point}];
      slot.header = h;
      slot.complete = true;
      break;
    }
    case MessageKind::advance: advanced_ = static_cast<std::int64_t>(h.sync_point); break;
    case MessageKind::bye: got_bye_ = true; break;
    case MessageKind::error:
      finished_ = true;
      failure_reported_ = true;  // the coupler knows, and tells everyone
      throw RunStopped(fmt::format("participant '{}': the coupler stopped the run: {}", name(), text_of(control_)));
    default:
      throw UserError(fmt::format("participant '{}': unexpected {} message from participant {}", name(),
                                  protocol::to_string(h.kind), h.sender));
  }
}

// The step of `window` may start when every input produced in a window >= 0 is
// here; a step with no such input waits for the coupler's advance instead.
bool Participant::released_by_data(std::uint64_t window) const {
  return std::any_of(welcome_.inputs.begin(), welcome_.inputs.end(), [&](const auto& in) { return window >= in.lag; });
}

bool Participant::ready(std::uint64_t window) const {
  for (const auto& in : welcome_.inputs) {
    if (window < in.lag) continue;
    auto it = arrivals_.find({in.field, window - in.lag});
    if (it == arrivals_.end() || !it->second.complete) return false;
  }
  return released_by_data(window) || advanced_ >= static_cast<std::int64_t>(window);
}

void Participant::start(std::uint64_t window) {
  for (const auto& in : welcome_.inputs) {
    if (window < in.lag) continue;
    const std::uint64_t produced_in = window - in.lag;
    auto it = arrivals_.find({in.field, produced_in});
    PFC_ASSERT(it != arrivals_.end() && it->second.complete, "participant '{}': field {} of window {} missing", name(),
               in.field, produced_in);
    Slot& now = inbox_[in.field];
    if (now.bytes.capacity() > 0) spare_buffers_.push_back(std::move(now.bytes));
    now = std::move(it->second);
    arrivals_.erase(it);
    // Anything older of this field is stale (a producer may have written twice).
    for (auto old = arrivals_.lower_bound({in.field, 0});
         old != arrivals_.end() && old->first.first == in.field && old->first.second < produced_in;) {
      if (old->second.complete) {
        spare_buffers_.push_back(std::move(old->second.bytes));
        old = arrivals_.erase(old);
      } else {
        ++old;
      }
    }
  }
}

void Participant::wait_for_bye() {
  send_pending_ack();
  while (!got_bye_) receive_one();
  finished_ = true;
  send_control(MessageKind::bye, protocol::encode_end_report(end_report_));
}

bool Participant::next_window(Window& w) {
  if (finished_) return false;
  if (in_window_) finish_window();
  const std::uint64_t k = next_index_;
  if (k >= welcome_.num_windows) {
    wait_for_bye();
    return false;
  }
  if (!released_by_data(k)) send_pending_ack();  // the coupler's advance may wait for it
  while (!ready(k)) {
    receive_one();
    if (got_bye_) {  // the coupler ended the run early (it says why in its own output)
      wait_for_bye();
      return false;
    }
  }
  start(k);
  current_ = Window{k, static_cast<double>(k) * welcome_.window, welcome_.window, welcome_.substeps};
  in_window_ = true;
  std::fill(written_.begin(), written_.end(), -1);
  w = current_;
  return true;
}

bool Participant::has(const std::string& field) const {
  auto it = inbox_.find(field_id(field));
  return it != inbox_.end() && it->second.complete;
}

FieldView Participant::read(const std::string& field) const {
  auto it = inbox_.find(field_id(field));
  if (it == inbox_.end() || !it->second.complete)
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
    throw UserError(
        fmt::format("participant '{}': write('{}') outside a window; call next_window() first", name(), field));
  const std::uint32_t id = field_id(field);
  auto out =
      std::find_if(welcome_.outputs.begin(), welcome_.outputs.end(), [&](const auto& o) { return o.field == id; });
  if (out == welcome_.outputs.end())
    throw UserError(
        fmt::format("participant '{}': write('{}'), but the case file does not say it offers '{}'; add it "
                    "to its offers or write another field",
                    name(), field, field));
  Header h;
  h.kind = MessageKind::data;
  h.sender = welcome_.participant_index;
  h.receiver = protocol::kCoupler;
  h.field = id;
  h.sync_point = current_.index;
  h.time = current_.time;
  protocol::describe_shape(h, type, shape);  // the transport computes the checksum (send_data)
  const std::vector<int> consumers(out->to.begin(), out->to.end());
  transport_->send_data(h, data, consumers, welcome_.trace);
  written_[id] = static_cast<std::int64_t>(h.payload_bytes);
  last_sent_ = Clock::now();
}

void Participant::heartbeat() {
  // A quarter of the coupler's silence timeout leaves room for a slow step.
  if (Clock::now() - last_sent_ < options_.timeout / 4) return;
  send_control(MessageKind::heartbeat);
}

void Participant::finish_window() {
  if (!in_window_) return;
  for (const auto& out : welcome_.outputs)
    if (written_[out.field] < 0) {
      const std::string message = fmt::format(
          "participant '{}' finished window {} without writing field '{}', which it offers in the case file", name(),
          current_.index, welcome_.fields.at(out.field).name);
      fail(message);
      throw UserError(message);
    }
  // The ack tells the coupler the bytes written per field (for its summary).
  PendingAck ack{current_.index, current_.time, std::vector<std::int64_t>(written_.size())};
  for (std::size_t f = 0; f < written_.size(); ++f) ack.bytes[f] = std::max<std::int64_t>(written_[f], 0);
  pending_acks_.push_back(std::move(ack));
  in_window_ = false;
  ++next_index_;
  if (Clock::now() - last_ack_sent_ >= kAckInterval || next_index_ >= welcome_.num_windows) send_pending_ack();
}

void Participant::send_pending_ack() {
  for (auto& ack : pending_acks_) {
    Header h;
    h.kind = MessageKind::ack;
    h.sender = welcome_.participant_index;
    h.receiver = protocol::kCoupler;
    h.sync_point = ack.window;
    h.time = ack.time;
    protocol::describe_payload(h, protocol::ElementType::i64, {ack.bytes.size()}, ack.bytes.data());
    transport_->send(h, ack.bytes.data());
  }
  if (pending_acks_.empty()) return;
  pending_acks_.clear();
  last_ack_sent_ = last_sent_ = Clock::now();
}

void Participant::fail(const std::string& message) {
  if (failure_reported_) return;
  failure_reported_ = true;
  finished_ = true;
  send_control(MessageKind::error, message);
}

}  // namespace pfc::client
