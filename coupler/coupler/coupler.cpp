#include "pfc/coupler/coupler.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <set>

#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"
#include "pfc/scheduler/coupling_scheme.hpp"
#include "pfc/trace/trace_writer.hpp"

namespace pfc::coupler {
namespace {
using protocol::Header;
using protocol::MessageKind;
using transport::Frame;
using Clock = std::chrono::steady_clock;

// Longest the coupler blocks in one receive, so liveness and silence are
// checked at least this often.
constexpr auto kPollSlice = std::chrono::milliseconds(100);

std::string text_of(const std::vector<std::byte>& bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::set<std::string> as_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }
}  // namespace

// Everything the coupler knows while a run goes on.
struct Coupler::State {
  const CaseConfig& config;
  transport::HubTransport& hub;
  trace::TraceWriter* trace;
  const LivenessCheck& alive;
  std::size_t n = 0;

  // A message being received from one participant: header seen, chunks pending.
  struct Incoming {
    bool active = false;
    Header header;
    std::uint64_t remaining = 0;
    std::vector<int> forward_to;
    std::unique_ptr<protocol::PayloadHasher> hasher;
    std::vector<std::byte> control;  // payload of non-data messages (small)
    std::vector<Frame> chunks;       // kept (shared, not copied) until the trace records the whole message
  };
  std::vector<Incoming> incoming;
  std::vector<Clock::time_point> last_heard;
  std::vector<bool> said_hello, said_bye;
  std::vector<std::int64_t> acked;                      // last acknowledged window, -1 none
  std::vector<std::vector<std::int64_t>> data_window;   // [participant][field] last window it sent
  std::uint64_t current = protocol::kNoSyncPoint;       // the sync point under way
  double current_time = 0;
  std::string waiting_for;                              // for error messages
  RunSummary summary;
  bool shutting_down = false;

  State(const CaseConfig& c, transport::HubTransport& h, trace::TraceWriter* t, const LivenessCheck& a)
      : config(c), hub(h), trace(t), alive(a), n(c.participants.size()), incoming(n), last_heard(n, Clock::now()),
        said_hello(n, false), said_bye(n, false), acked(n, -1),
        data_window(n, std::vector<std::int64_t>(c.fields.size(), -1)) {
    summary.bytes_per_field.assign(c.fields.size(), 0);
  }

  const std::string& name(std::size_t p) const { return config.participants.at(p).name; }

  std::string where() const {
    if (current == protocol::kNoSyncPoint) return shutting_down ? "at the end of the run" : "during start-up";
    return fmt::format("at sync point {} (t = {:.6g} s)", current, current_time);
  }

  // Sends a coupler message (header + small payload) to one participant and traces it.
  void send_control(int p, MessageKind kind, const std::string& text = {}) {
    Header h;
    h.kind = kind;
    h.sender = protocol::kCoupler;
    h.receiver = static_cast<std::uint16_t>(p);
    h.sync_point = current;
    h.time = current_time;
    if (!text.empty()) protocol::describe_payload(h, protocol::ElementType::u8, {text.size()}, text.data());
    std::byte head[protocol::kHeaderSize];
    protocol::encode_header(h, head);
    hub.send(p, Frame::copy_of(head, sizeof head));
    for (std::size_t off = 0; off < text.size(); off += transport::kChunkBytes)
      hub.send(p, Frame::copy_of(text.data() + off, std::min(transport::kChunkBytes, text.size() - off)));
    if (trace) trace->record(h, text.data());
    ++summary.messages;
  }

  // Stops the run: tells every participant why, keeps the trace, throws.
  [[noreturn]] void fail(const std::string& message) {
    if (!shutting_down || current != protocol::kNoSyncPoint) {
      shutting_down = true;
      for (std::size_t p = 0; p < n; ++p)
        if (said_hello[p] && !said_bye[p]) {
          try {
            send_control(static_cast<int>(p), MessageKind::error, message);
          } catch (...) {
            // a participant that is gone cannot be told; the others still are
          }
        }
      hub.flush(std::chrono::milliseconds(2000));
      if (trace) trace->flush();
    }
    throw UserError(message);
  }

  void check_liveness() {
    if (!alive) return;
    for (std::size_t p = 0; p < n; ++p) {
      if (said_bye[p]) continue;
      if (auto death = alive(static_cast<int>(p))) {
        said_bye[p] = true;
        fail(fmt::format("participant '{}' {} {} while the coupler was waiting for {}", name(p), *death, where(),
                         waiting_for));
      }
    }
  }

  // Receives frames until `done()` holds. `watch` is the participant whose silence
  // counts (-1: everyone who has not said hello yet), `limit` the silence allowed.
  template <class Done>
  void pump(Done done, int watch, std::chrono::milliseconds limit, const std::string& timeout_advice) {
    while (!done()) {
      int p = -1;
      Frame frame;
      if (hub.receive(kPollSlice, p, frame)) {
        PFC_ASSERT(p >= 0 && static_cast<std::size_t>(p) < n, "hub returned participant {} of {}", p, n);
        last_heard[p] = Clock::now();
        on_frame(p, frame);
        continue;
      }
      check_liveness();
      const auto now = Clock::now();
      for (std::size_t q = 0; q < n; ++q) {
        const bool watched = watch >= 0 ? static_cast<int>(q) == watch : !said_hello[q];
        if (watched && now - last_heard[q] > limit)
          fail(fmt::format("participant '{}' {} in {:.3g} s {} while the coupler was waiting for {}; {}", name(q),
                           said_hello[q] ? "sent nothing" : "did not connect",
                           std::chrono::duration<double>(limit).count(), where(), waiting_for, timeout_advice));
      }
    }
  }

  void on_frame(int p, const Frame& frame) {
    Incoming& in = incoming[p];
    if (in.active) {
      if (frame.size() > in.remaining)
        fail(fmt::format("participant '{}' sent {} payload bytes more than its {} message announced {}", name(p),
                         frame.size() - in.remaining, protocol::to_string(in.header.kind), where()));
      for (int c : in.forward_to) hub.send(c, frame);
      if (trace) in.chunks.push_back(frame);
      in.hasher->update(frame.data(), frame.size());
      if (in.header.kind != MessageKind::data)
        in.control.insert(in.control.end(), frame.data(), frame.data() + frame.size());
      in.remaining -= frame.size();
      if (in.remaining == 0) complete(p);
      return;
    }
    Header h;
    try {
      if (frame.size() != protocol::kHeaderSize)
        throw protocol::DecodeError(fmt::format("a header frame of {} bytes, expected {}", frame.size(),
                                                protocol::kHeaderSize));
      h = protocol::decode_header(frame.data(), frame.size());
    } catch (const protocol::DecodeError& e) {
      fail(fmt::format("participant '{}' sent a malformed message {}: {}", name(p), where(), e.what()));
    }
    if (h.kind != MessageKind::hello && h.sender != p)
      fail(fmt::format("participant '{}' sent a {} message claiming to be participant {} {}", name(p),
                       protocol::to_string(h.kind), h.sender, where()));
    in = Incoming{};
    in.active = true;
    in.header = h;
    in.remaining = h.payload_bytes;
    in.hasher = std::make_unique<protocol::PayloadHasher>();
    if (h.kind == MessageKind::data) begin_data(p, h);
    if (in.remaining == 0) complete(p);
  }

  // A data header: check it against the schedule and forward it (re-addressed) to the consumers.
  void begin_data(int p, const Header& h) {
    if (h.field >= config.fields.size())
      fail(fmt::format("participant '{}' sent data of unknown field id {} {}", name(p), h.field, where()));
    const FieldConfig& field = config.fields[h.field];
    if (field.producer != name(p))
      fail(fmt::format("participant '{}' sent field '{}' {}, but the case file says '{}' offers it", name(p),
                       field.name, where(), field.producer));
    if (h.sync_point != current)
      fail(fmt::format("participant '{}' sent field '{}' for sync point {} {}; data must belong to the window under way",
                       name(p), field.name, h.sync_point, where()));
    Incoming& in = incoming[p];
    for (const auto& consumer : field.consumers) {
      const int c = config.participant_index(consumer);
      in.forward_to.push_back(c);
      Header out = h;
      out.receiver = static_cast<std::uint16_t>(c);
      std::byte head[protocol::kHeaderSize];
      protocol::encode_header(out, head);
      hub.send(c, Frame::copy_of(head, sizeof head));
    }
    summary.bytes_forwarded += h.payload_bytes * field.consumers.size();
    summary.bytes_per_field[h.field] += h.payload_bytes;
  }

  void complete(int p) {
    Incoming& in = incoming[p];
    in.active = false;
    const Header& h = in.header;
    // Recorded whole, once complete: frames of different participants may interleave.
    if (trace) {
      trace->begin_message(h);
      for (const Frame& f : in.chunks) trace->append_payload(f.data(), f.size());
      trace->end_message();
      in.chunks.clear();
    }
    try {
      protocol::verify_payload_checksum(h, in.hasher->digest());
    } catch (const protocol::DecodeError& e) {
      fail(fmt::format("participant '{}': {} {}", name(p), e.what(), where()));
    }
    ++summary.messages;
    switch (h.kind) {
      case MessageKind::hello: on_hello(p, text_of(in.control)); break;
      case MessageKind::data: data_window[p][h.field] = static_cast<std::int64_t>(h.sync_point); break;
      case MessageKind::ack:
        if (h.sync_point != current)
          fail(fmt::format("participant '{}' acknowledged sync point {} {}", name(p), h.sync_point, where()));
        acked[p] = static_cast<std::int64_t>(h.sync_point);
        break;
      case MessageKind::heartbeat: break;
      case MessageKind::error:
        said_bye[p] = true;  // it has stopped: do not tell it again
        fail(fmt::format("participant '{}' reported an error {}: {}", name(p), where(), text_of(in.control)));
      case MessageKind::bye:
        said_bye[p] = true;
        if (!shutting_down)
          fail(fmt::format("participant '{}' left the run {} before the end (t_end = {:.6g} s)", name(p), where(),
                           config.end_time));
        break;
      default:
        fail(fmt::format("participant '{}' sent a {} message, which only the coupler sends", name(p),
                         protocol::to_string(h.kind)));
    }
  }

  void on_hello(int p, const std::string& text) {
    protocol::Hello hello;
    try {
      hello = protocol::decode_hello(text);
    } catch (const protocol::DecodeError& e) {
      fail(fmt::format("participant '{}' sent a malformed hello: {}", name(p), e.what()));
    }
    const ParticipantConfig& expected = config.participants[p];
    std::vector<std::string> problems;
    if (hello.name != expected.name) problems.push_back(fmt::format("it calls itself '{}'", hello.name));
    if (hello.protocol_version != protocol::kVersion)
      problems.push_back(fmt::format("it speaks protocol version {}, the coupler {}; rebuild it against this pfc",
                                     hello.protocol_version, protocol::kVersion));
    if (!hello.case_hash.empty() && hello.case_hash != config.hash)
      problems.push_back(fmt::format("it was started with a case file of hash {}, the coupler's {} has hash {}",
                                     hello.case_hash, config.path, config.hash));
    if (hello.role != expected.role)
      problems.push_back(fmt::format("its role is '{}', the case file says '{}'", hello.role, expected.role));
    if (as_set(hello.offers) != as_set(expected.offers))
      problems.push_back(fmt::format("it offers [{}], the case file says [{}]", fmt::join(hello.offers, ", "),
                                     fmt::join(expected.offers, ", ")));
    if (as_set(hello.needs) != as_set(expected.needs))
      problems.push_back(fmt::format("it needs [{}], the case file says [{}]", fmt::join(hello.needs, ", "),
                                     fmt::join(expected.needs, ", ")));
    said_hello[p] = true;
    if (!problems.empty())
      fail(fmt::format("participant '{}' (pid {} on {}) refused at connect: {}; fix the participant or "
                       "participants[{}] in {}",
                       expected.name, hello.pid, hello.host, fmt::join(problems, "; "), p, config.path));
  }
};

Coupler::Coupler(const CaseConfig& config, transport::HubTransport& hub, trace::TraceWriter* trace, LivenessCheck alive,
                 ProgressCallback progress)
    : config_(config), hub_(hub), trace_(trace), alive_(std::move(alive)), progress_(std::move(progress)) {}

RunSummary Coupler::run() {
  const auto started = Clock::now();
  State s(config_, hub_, trace_, alive_);
  const auto scheme = scheduler::make_coupling_scheme(config_);
  const auto ms = [](double seconds) { return std::chrono::milliseconds(static_cast<long long>(seconds * 1000)); };
  const auto timeout = ms(config_.transport.timeout);
  const std::string timeout_advice = fmt::format(
      "it may hang or be slower than allowed: raise transport.timeout in {}, or call heartbeat() in long computations",
      config_.path);

  // 1. Handshake: every participant says hello, then each gets its welcome.
  s.waiting_for = "every participant to connect and say hello";
  s.pump([&] { return std::all_of(s.said_hello.begin(), s.said_hello.end(), [](bool b) { return b; }); }, -1,
         ms(config_.transport.connect_timeout),
         fmt::format("check its log, or raise transport.connect_timeout in {}", config_.path));
  for (std::size_t p = 0; p < s.n; ++p) {
    protocol::Welcome w;
    w.participant_index = static_cast<std::uint16_t>(p);
    for (const auto& f : config_.fields) w.fields.push_back({f.name, f.id});
    w.window = config_.window;
    w.end_time = config_.end_time;
    w.num_windows = static_cast<std::uint64_t>(config_.num_windows);
    w.substeps = config_.participants[p].substeps;
    w.case_name = config_.name;
    s.send_control(static_cast<int>(p), MessageKind::welcome, protocol::encode_welcome(w));
  }

  // 2. The sync points, in order: each step advances one participant and waits for its data and ack.
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(config_.num_windows); ++k) {
    const scheduler::SyncPoint sp = scheme->sync_point(k);
    s.current = k;
    s.current_time = sp.time;
    for (const auto& step : sp.steps) {
      const int p = step.participant;
      s.send_control(p, MessageKind::advance);
      s.last_heard[p] = Clock::now();
      s.waiting_for = fmt::format("its data and ack of window {}", k);
      s.pump([&] { return s.acked[p] == static_cast<std::int64_t>(k); }, p, timeout, timeout_advice);
      for (const auto& d : step.outputs)
        if (s.data_window[p][d.field] != static_cast<std::int64_t>(k))
          s.fail(fmt::format("participant '{}' acknowledged window {} without sending field '{}', which it offers in {}",
                             s.name(p), k, config_.fields[d.field].name, config_.path));
    }
    if (trace_) trace_->flush();  // a crash from here on leaves the trace readable up to this window
    if (progress_) {
      Progress pr;
      pr.windows_done = k + 1;
      pr.windows_total = static_cast<std::uint64_t>(config_.num_windows);
      pr.time = sp.time + config_.window;
      pr.end_time = config_.end_time;
      pr.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
      pr.bytes_forwarded = s.summary.bytes_forwarded;
      progress_(pr);
    }
  }

  // 3. Normal end: bye to all, and wait for each to say bye back.
  s.shutting_down = true;
  s.current = protocol::kNoSyncPoint;
  for (std::size_t p = 0; p < s.n; ++p) s.send_control(static_cast<int>(p), MessageKind::bye);
  s.waiting_for = "every participant to say bye at the end";
  for (std::size_t p = 0; p < s.n; ++p) {
    s.last_heard[p] = Clock::now();
    s.pump([&] { return bool(s.said_bye[p]); }, static_cast<int>(p), timeout, timeout_advice);
  }
  hub_.flush(std::chrono::milliseconds(5000));
  if (trace_) trace_->flush();
  s.summary.windows = static_cast<std::uint64_t>(config_.num_windows);
  s.summary.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return s.summary;
}

}  // namespace pfc::coupler
