#include "pfc/coupler/coupler.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <memory>
#include <set>

#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"
#include "pfc/scheduler/coupling_scheme.hpp"
#include "pfc/trace/trace_recorder.hpp"
#include "pfc/trace/trace_writer.hpp"

namespace pfc::coupler {
namespace {
using protocol::Header;
using protocol::MessageKind;
using Clock = std::chrono::steady_clock;

// Longest the coupler blocks in one receive, so liveness, silence and a stop
// signal are checked at least this often (a job launcher's SIGTERM may be
// followed by SIGKILL within a second: the trace must be flushed before).
constexpr auto kPollSlice = std::chrono::milliseconds(20);

std::string text_of(const std::vector<std::byte>& bytes) {
  return std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

std::set<std::string> as_set(const std::vector<std::string>& v) { return {v.begin(), v.end()}; }

// A step whose participant receives nothing from another participant before it
// (e.g. the first of the order in window 0) is started by an advance from the
// coupler; every other step starts when its participant has the data it needs
// (docs/architecture.md).
bool released_by_data(const scheduler::Step& step) {
  return std::any_of(step.inputs.begin(), step.inputs.end(), [](const auto& in) { return in.produced_in >= 0; });
}

// What each participant does in every window, for its welcome: direct data paths
// need a schedule each participant can follow on its own, i.e. the same steps
// in every window. Checked over all windows here.
struct ParticipantPlan {
  std::vector<protocol::ScheduledInput> inputs;
  std::vector<protocol::ScheduledOutput> outputs;
};
std::vector<ParticipantPlan> plan_participants(const CaseConfig& config, const scheduler::CouplingScheme& scheme) {
  const std::size_t n = config.participants.size();
  std::vector<ParticipantPlan> plans(n);
  const auto windows = static_cast<std::uint64_t>(config.num_windows);
  auto not_periodic = [&](std::uint64_t k, const std::string& why) {
    return UserError(
        fmt::format("coupling scheme '{}' of {}: window {} {}; pfc's participants exchange data directly "
                    "and need the same steps in every window",
                    scheme.name(), config.path, k, why));
  };
  // Lags from window 1 (window 0 has no earlier values), outputs from window 0.
  const scheduler::SyncPoint first = scheme.sync_point(0);
  const scheduler::SyncPoint steady = scheme.sync_point(windows > 1 ? 1 : 0);
  std::vector<bool> seen(n, false);
  for (const auto& step : first.steps) {
    const auto p = static_cast<std::size_t>(step.participant);
    if (seen[p]) throw not_periodic(0, "has two steps of participant '" + config.participants[p].name + "'");
    seen[p] = true;
    for (const auto& d : step.outputs) {
      protocol::ScheduledOutput out{d.field, {}};
      for (int c : d.to) out.to.push_back(static_cast<std::uint16_t>(c));
      plans[p].outputs.push_back(out);
    }
  }
  for (const auto& step : steady.steps) {
    const auto p = static_cast<std::size_t>(step.participant);
    for (const auto& in : step.inputs) {
      const int from = config.participant_index(config.fields[in.field].producer);
      const std::uint64_t lag = windows > 1 ? (in.produced_in < 0 ? 0 : 1 - static_cast<std::uint64_t>(in.produced_in))
                                            : (in.produced_in < 0 ? 1 : 0);
      plans[p].inputs.push_back({in.field, static_cast<std::uint16_t>(from), lag});
    }
  }
  for (std::uint64_t k = 0; k < windows; ++k) {
    const scheduler::SyncPoint sp = k == 0 ? first : scheme.sync_point(k);
    if (sp.steps.size() != first.steps.size()) throw not_periodic(k, "has a different number of steps");
    for (std::size_t i = 0; i < sp.steps.size(); ++i) {
      const auto& step = sp.steps[i];
      const auto p = static_cast<std::size_t>(step.participant);
      if (step.participant != first.steps[i].participant) throw not_periodic(k, "has another order");
      if (step.inputs.size() != plans[p].inputs.size()) throw not_periodic(k, "has other inputs");
      for (std::size_t j = 0; j < step.inputs.size(); ++j) {
        const auto& planned = plans[p].inputs[j];
        const std::int64_t expected = k >= planned.lag ? static_cast<std::int64_t>(k - planned.lag) : -1;
        if (step.inputs[j].field != planned.field || step.inputs[j].produced_in != expected)
          throw not_periodic(k, "gives '" + config.participants[p].name + "' other inputs");
      }
      if (step.outputs.size() != plans[p].outputs.size()) throw not_periodic(k, "has other outputs");
    }
  }
  return plans;
}
}  // namespace

// Everything the coupler knows while a run goes on.
struct Coupler::State {
  const CaseConfig& config;
  transport::HubTransport& hub;
  trace::TraceRecorder* trace;  // null: tracing off
  const LivenessCheck& alive;
  const std::atomic<int>* stop_signal = nullptr;
  // Called while the coupler waits (for the progress display): whom it awaits, since when.
  std::function<void(int watch, Clock::time_point since)> on_wait;
  std::size_t n = 0;

  std::vector<Clock::time_point> last_heard;
  std::vector<bool> said_hello, said_bye;
  std::vector<std::string> data_endpoints;  // from each hello, for the welcomes
  std::vector<std::int64_t> acked;          // last acknowledged window, -1 none
  // Last window each participant is known to have finished: its own acks, or a
  // later ack of a consumer whose step needed that window's data (acks go in
  // batches, so a participant that dies may not have sent its last ones).
  std::vector<std::int64_t> finished;
  std::vector<ParticipantPlan> plans;
  std::uint64_t current = protocol::kNoSyncPoint;  // the sync point under way
  double current_time = 0;
  std::string waiting_for;  // for error messages
  RunSummary summary;
  bool shutting_down = false;

  State(const CaseConfig& c, transport::HubTransport& h, trace::TraceRecorder* t, const LivenessCheck& a)
      : config(c),
        hub(h),
        trace(t),
        alive(a),
        n(c.participants.size()),
        last_heard(n, Clock::now()),
        said_hello(n, false),
        said_bye(n, false),
        data_endpoints(n),
        acked(n, -1),
        finished(n, -1) {
    summary.bytes_per_field.assign(c.fields.size(), 0);
    summary.end_reports.assign(n, {});
  }

  const std::string& name(std::size_t p) const { return config.participants.at(p).name; }

  std::string where() const {
    if (current == protocol::kNoSyncPoint) return shutting_down ? "at the end of the run" : "during start-up";
    return fmt::format("at sync point {} (t = {:.6g} s)", current, current_time);
  }
  // Where participant p is: the window after the last one it is known to have
  // finished, when that is past the coupler's own walk (which follows the acks).
  std::string where(std::size_t p) const {
    if (current == protocol::kNoSyncPoint) return where();
    const auto at = static_cast<std::uint64_t>(std::max(acked[p], finished[p]) + 1);
    if (at <= current || at >= static_cast<std::uint64_t>(config.num_windows)) return where();
    return fmt::format("at sync point {} (t = {:.6g} s)", at, static_cast<double>(at) * config.window);
  }

  void note_ack(std::size_t p, std::uint64_t window) {
    acked[p] = static_cast<std::int64_t>(window);
    finished[p] = std::max(finished[p], acked[p]);
    for (const auto& in : plans[p].inputs)
      if (window >= in.lag) finished[in.from] = std::max(finished[in.from], static_cast<std::int64_t>(window - in.lag));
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
    hub.send(p, h, text.data());
    if (trace) trace->record(h, text.data());
    ++summary.messages;
  }

  // Stops the run: tells every participant why, keeps the trace, throws.
  [[noreturn]] void fail(const std::string& message) {
    if (!shutting_down || current != protocol::kNoSyncPoint) {
      shutting_down = true;
      // Everyone is told, also a participant that has not said hello yet: it
      // would otherwise wait for its welcome, and a job launcher that waits
      // for every program of the job would wait for it (docs/architecture.md).
      for (std::size_t p = 0; p < n; ++p)
        if (!said_bye[p]) {
          try {
            send_control(static_cast<int>(p), MessageKind::error, message);
          } catch (...) {
            // a participant that is gone cannot be told; the others still are
          }
        }
      // The trace first: after a SIGTERM the time left is short, and a
      // participant that is gone may hold up the hub's flush.
      if (trace) {
        try {
          trace->drain();
        } catch (const std::exception& e) {
          spdlog::error("{}", e.what());  // the run's own failure is the message that counts
        }
      }
      hub.flush(std::chrono::milliseconds(2000));
      hub.run_failed();
    }
    throw UserError(message);
  }

  void check_liveness() {
    if (!alive) return;
    for (std::size_t p = 0; p < n; ++p) {
      if (said_bye[p]) continue;
      if (auto death = alive(static_cast<int>(p))) {
        said_bye[p] = true;
        fail(fmt::format("participant '{}' {} {} while the coupler was waiting for {}", name(p), *death, where(p),
                         waiting_for));
      }
    }
  }

  // Receives frames until `done()` holds. `watch` is the participant whose silence
  // counts (-1: everyone who has not said hello yet), `limit` the silence allowed.
  template <class Done>
  void pump(Done done, int watch, std::chrono::milliseconds limit, const std::string& timeout_advice) {
    const auto wait_began = Clock::now();
    while (!done()) {
      int p = -1;
      transport::HubMessage message;
      bool got = false;
      try {
        got = hub.receive(kPollSlice, p, message);
      } catch (const transport::MalformedMessage& e) {
        fail(fmt::format("participant '{}' sent a malformed message {}: {}",
                         name(static_cast<std::size_t>(e.participant())), where(), e.what()));
      }
      if (got) {
        PFC_ASSERT(p >= 0 && static_cast<std::size_t>(p) < n, "hub returned participant {} of {}", p, n);
        last_heard[p] = Clock::now();
        on_message(p, message);
        continue;
      }
      check_liveness();
      if (on_wait) on_wait(watch, wait_began);
      if (stop_signal && *stop_signal != 0)
        fail(
            fmt::format("the coupler was stopped by signal {} {} while it was waiting for {} (a job launcher sends "
                        "it when another process of the job ended; its messages name that process)",
                        stop_signal->load(), where(), waiting_for));
      const auto now = Clock::now();
      for (std::size_t q = 0; q < n; ++q) {
        const bool watched = watch >= 0 ? static_cast<int>(q) == watch : !said_hello[q];
        if (watched && now - last_heard[q] > limit)
          fail(fmt::format("participant '{}' {} in {:.3g} s {} while the coupler was waiting for {}; {}", name(q),
                           said_hello[q] ? "sent nothing" : "did not connect",
                           std::chrono::duration<double>(limit).count(), where(q), waiting_for, timeout_advice));
      }
    }
  }

  // A whole message from participant p (framing and checksum checked by the hub).
  void on_message(int p, transport::HubMessage& message) {
    const Header& h = message.header;
    if (h.kind != MessageKind::hello && h.sender != p)
      fail(fmt::format("participant '{}' sent a {} message claiming to be participant {} {}", name(p),
                       protocol::to_string(h.kind), h.sender, where()));
    if (h.kind == MessageKind::data) {
      check_data(p, h);
      // Data reaches the coupler only as the trace's copy (the consumers get it
      // straight from the producer): its frames are recorded as they came.
      trace->record(h, std::move(message.payload));
      ++summary.messages;
      return;
    }
    const std::vector<std::byte> payload = message.payload_bytes();
    if (trace) trace->record(h, payload.data());
    ++summary.messages;
    switch (h.kind) {
      case MessageKind::hello: on_hello(p, text_of(payload)); break;
      case MessageKind::ack:
        if (h.sync_point != static_cast<std::uint64_t>(acked[p] + 1) ||
            h.sync_point >= static_cast<std::uint64_t>(config.num_windows))
          fail(fmt::format("participant '{}' acknowledged sync point {} after {} {}", name(p), h.sync_point, acked[p],
                           where()));
        count_acked_bytes(p, h, payload);
        note_ack(static_cast<std::size_t>(p), h.sync_point);
        break;
      case MessageKind::heartbeat: break;
      case MessageKind::error:
        said_bye[p] = true;  // it has stopped: do not tell it again
        fail(fmt::format("participant '{}' reported an error {}: {}", name(p),
                         h.sync_point == protocol::kNoSyncPoint
                             ? where()
                             : fmt::format("at sync point {} (t = {:.6g} s)", h.sync_point, h.time),
                         text_of(payload)));
      case MessageKind::bye:
        said_bye[p] = true;
        summary.end_reports[p] = text_of(payload);
        if (!shutting_down)
          fail(fmt::format("participant '{}' left the run {} before the end (t_end = {:.6g} s)", name(p), where(),
                           config.end_time));
        break;
      default:
        fail(fmt::format("participant '{}' sent a {} message, which only the coupler sends", name(p),
                         protocol::to_string(h.kind)));
    }
  }

  // A data message (the trace's copy of a message sent to the consumers): check it against the schedule.
  void check_data(int p, const Header& h) {
    if (h.field >= config.fields.size())
      fail(fmt::format("participant '{}' sent data of unknown field id {} {}", name(p), h.field, where()));
    const FieldConfig& field = config.fields[h.field];
    if (field.producer != name(p))
      fail(fmt::format("participant '{}' sent field '{}' {}, but the case file says '{}' offers it", name(p),
                       field.name, where(), field.producer));
    const auto window = static_cast<std::uint64_t>(acked[p] + 1);
    if (h.sync_point < window || h.sync_point >= static_cast<std::uint64_t>(config.num_windows))
      fail(fmt::format("participant '{}' sent field '{}' for sync point {} after it acknowledged window {} {}", name(p),
                       field.name, h.sync_point, acked[p], where()));
    if (!trace)
      fail(fmt::format("participant '{}' sent a copy of field '{}' to the coupler, but tracing is off {}", name(p),
                       field.name, where()));
  }

  // An ack carries the payload bytes of each field the participant sent in the
  // window (i64 per field id), for the run's summary and progress.
  void count_acked_bytes(int p, const Header& h, const std::vector<std::byte>& payload) {
    if (h.payload_bytes == 0) return;
    if (h.element_type != protocol::ElementType::i64 || h.element_count() != config.fields.size())
      fail(fmt::format("participant '{}' sent an ack with a {} payload of {} elements, expected i64 x {} {}", name(p),
                       protocol::to_string(h.element_type), h.element_count(), config.fields.size(), where()));
    for (std::size_t f = 0; f < config.fields.size(); ++f) {
      std::int64_t bytes = 0;
      std::memcpy(&bytes, payload.data() + f * sizeof bytes, sizeof bytes);
      if (bytes <= 0) continue;
      summary.bytes_per_field[f] += static_cast<std::uint64_t>(bytes);
      summary.bytes_exchanged += static_cast<std::uint64_t>(bytes) * config.fields[f].consumers.size();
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
    data_endpoints[p] = hello.data_endpoint;
    if (!problems.empty())
      fail(
          fmt::format("participant '{}' (pid {} on {}) refused at connect: {}; fix the participant or "
                      "participants[{}] in {}",
                      expected.name, hello.pid, hello.host, fmt::join(problems, "; "), p, config.path));
  }
};

Coupler::Coupler(const CaseConfig& config, transport::HubTransport& hub, trace::TraceWriter* trace, LivenessCheck alive,
                 ProgressCallback progress)
    : config_(config), hub_(hub), trace_(trace), alive_(std::move(alive)), progress_(std::move(progress)) {}

RunSummary Coupler::run() {
  const auto started = Clock::now();
  // The trace is written on a thread of its own; the recorder drains it before run() returns or throws.
  std::unique_ptr<trace::TraceRecorder> recorder;
  if (trace_) recorder = std::make_unique<trace::TraceRecorder>(*trace_);
  State s(config_, hub_, recorder.get(), alive_);
  s.stop_signal = stop_signal_;
  const auto since_start = [&](Clock::time_point t) { return std::chrono::duration<double>(t - started).count(); };
  const auto num_windows = static_cast<std::uint64_t>(config_.num_windows);
  if (progress_)
    s.on_wait = [&](int watch, Clock::time_point since) {
      Progress pr;
      const bool running = s.current != protocol::kNoSyncPoint;
      pr.windows_done = running ? s.current : (s.shutting_down ? num_windows : 0);
      pr.windows_total = num_windows;
      pr.time = running ? s.current_time : (s.shutting_down ? config_.end_time : 0);
      pr.end_time = config_.end_time;
      pr.wall_seconds = since_start(Clock::now());
      pr.bytes_exchanged = s.summary.bytes_exchanged;
      pr.waiting = true;
      pr.waiting_for = watch >= 0 ? s.name(static_cast<std::size_t>(watch)) : "";
      pr.waiting_since = since_start(since);
      progress_(pr);
    };
  const auto scheme = scheduler::make_coupling_scheme(config_);
  s.plans = plan_participants(config_, *scheme);
  const auto& plans = s.plans;
  const auto ms = [](double seconds) { return std::chrono::milliseconds(static_cast<long long>(seconds * 1000)); };
  const auto timeout = ms(config_.transport.timeout);
  const std::string timeout_advice = fmt::format(
      "it may hang or be slower than allowed: raise transport.timeout in {}, or call heartbeat() in long computations",
      config_.path);

  // 1. Handshake: every participant says hello, then each gets its welcome
  //    with its schedule and everyone's data endpoint.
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
    for (std::size_t q = 0; q < s.n; ++q) w.peers.push_back({config_.participants[q].name, s.data_endpoints[q]});
    w.inputs = plans[p].inputs;
    w.outputs = plans[p].outputs;
    w.trace = recorder != nullptr;
    s.send_control(static_cast<int>(p), MessageKind::welcome, protocol::encode_welcome(w));
  }

  // 2. The sync points, in order. The coupler follows each participant's acks;
  //    the data goes straight from producer to consumers, and a step starts when
  //    its participant has its data (or, with nothing to wait for, the coupler's advance).
  for (std::uint64_t k = 0; k < static_cast<std::uint64_t>(config_.num_windows); ++k) {
    const scheduler::SyncPoint sp = scheme->sync_point(k);
    s.current = k;
    s.current_time = sp.time;
    for (const auto& step : sp.steps) {
      const int p = step.participant;
      if (!released_by_data(step)) s.send_control(p, MessageKind::advance);
      s.last_heard[p] = Clock::now();
      s.waiting_for = fmt::format("its ack of window {}", k);
      s.pump([&] { return s.acked[p] >= static_cast<std::int64_t>(k); }, p, timeout, timeout_advice);
    }
    if (recorder) {
      recorder->flush();  // once written, a crash leaves the trace readable up to this window
      try {
        recorder->check();
      } catch (const UserError& e) {
        s.fail(e.what());
      }
    }
    if (progress_) {
      Progress pr;
      pr.windows_done = k + 1;
      pr.windows_total = static_cast<std::uint64_t>(config_.num_windows);
      pr.time = sp.time + config_.window;
      pr.end_time = config_.end_time;
      pr.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
      pr.bytes_exchanged = s.summary.bytes_exchanged;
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
  if (recorder) {
    try {
      recorder->drain();
    } catch (const UserError& e) {
      s.fail(e.what());
    }
  }
  s.summary.windows = static_cast<std::uint64_t>(config_.num_windows);
  s.summary.wall_seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return s.summary;
}

}  // namespace pfc::coupler
