#pragma once
// The client library a participant (a solver adapter) links. The coupler keeps
// the schedule and the trace; the data goes straight to the participants that
// need it (docs/architecture.md). A backend's main loop is:
//
//   pfc::client::Participant p("dem", {"particle_state"}, {"particle_forces"});
//   pfc::client::Window w;
//   while (p.next_window(w)) {            // blocks until the coupler says "advance"
//     if (p.has("particle_forces")) use(p.read("particle_forces"));
//     for (int s = 0; s < w.substeps; ++s) { step(); p.heartbeat(); }
//     p.write("particle_state", data, n);
//     p.finish_window();                  // ack: this window is done
//   }
//
// test_participants/dummy_participant.cpp is a complete example.
// Where to connect comes from the environment set by `pfc run`: PFC_PARTICIPANT,
// PFC_TRANSPORT, PFC_ENDPOINT, PFC_CASE.
//
// Errors, and the exit code a program gives for each
// (pfc/core/exit_codes.hpp, docs/architecture.md "Exit codes"):
//   RunStopped        the coupler ended the run (another participant failed):
//                     exit_code::kRunStopped; nothing to report back
//   UserError         the program's input is wrong: report it with fail(),
//                     exit_code::kUserError
//   MalformedMessage  a message on the wire could not be decoded; already
//                     reported to the coupler: exit_code::kInternalError
// fail() sends one report at most and none once the coupler has stopped the
// run, so a program's handlers may call it for any failure.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/end_report.hpp"
#include "pfc/protocol/handshake.hpp"
#include "pfc/protocol/header.hpp"
#include "pfc/transport/transport.hpp"

namespace pfc::client {

// The coupler stopped the run: another participant failed, went silent or
// left, and the coupler's message (what()) names it. The coupler knows: there
// is nothing to report back.
class RunStopped : public UserError {
 public:
  explicit RunStopped(const std::string& message) : UserError(message) {}
};

// A message that reached this participant could not be decoded
// (protocol::DecodeError: corrupted, truncated, of another protocol version).
// Not the user's to fix: a bug of pfc, or a program that is not a pfc
// participant writing to its sockets. The client library has already reported
// it to the coupler (once the welcome gave it its place in the run).
class MalformedMessage : public std::runtime_error {
 public:
  explicit MalformedMessage(const std::string& message) : std::runtime_error(message) {}
};

struct Window {
  std::uint64_t index = 0;  // sync point
  double time = 0;          // window start [s]
  double length = 0;        // [s]
  int substeps = 1;         // the participant's own steps in it
};

struct FieldView {
  const protocol::Header* header = nullptr;  // shape, element type, window it was produced in
  const std::byte* bytes = nullptr;
  const double* f64() const { return reinterpret_cast<const double*>(bytes); }
  std::uint64_t count() const { return header->element_count(); }
};

struct ConnectOptions {
  std::string participant;                   // PFC_PARTICIPANT
  std::string transport;                     // PFC_TRANSPORT (default zmq)
  std::string endpoint;                      // PFC_ENDPOINT
  std::string case_file;                     // PFC_CASE: its hash is compared with the coupler's
  std::chrono::milliseconds timeout{30000};  // PFC_TIMEOUT [s]: how long a message may take to arrive once announced
  static ConnectOptions from_environment();
};

class Participant {
 public:
  // Connects, says hello and waits for the coupler's welcome. Throws pfc::UserError
  // when refused (the coupler's message says why).
  Participant(std::string role, std::vector<std::string> offers, std::vector<std::string> needs,
              ConnectOptions options = ConnectOptions::from_environment());
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const protocol::Welcome& welcome() const { return welcome_; }
  const std::string& name() const { return options_.participant; }

  // Waits until this participant's next window may start. True: compute window
  // `w`; the fields it receives for it are readable. False: the run ended normally.
  bool next_window(Window& w);

  bool has(const std::string& field) const;
  FieldView read(const std::string& field) const;  // throws UserError if not received

  void write(const std::string& field, const double* data, std::uint64_t count);
  void write(const std::string& field, protocol::ElementType type, const std::vector<std::uint64_t>& shape,
             const void* data);

  // Tells the coupler this participant is alive during a long computation;
  // rate-limited, so calling it every substep is cheap.
  void heartbeat();
  void finish_window();  // ack of the current window
  // Reports a failure to the coupler, which stops the run naming this
  // participant. Once: a second call, or a call after the coupler stopped the
  // run (RunStopped), sends nothing.
  void fail(const std::string& message);
  // What this participant says about the whole run in its bye (counters, notes,
  // warnings; `pfc run` prints them in its summary). The last one set goes.
  void set_end_report(protocol::EndReport report) { end_report_ = std::move(report); }

 private:
  // A received array: its header and bytes (buffers are reused from window to window).
  struct Slot {
    protocol::Header header;
    std::vector<std::byte> bytes;
    bool complete = false;
  };
  void send_control(protocol::MessageKind kind, const std::string& text = {});
  std::uint32_t field_id(const std::string& name) const;
  std::byte* place(const protocol::Header& header);  // the transport's PayloadSink
  // transport_->receive: a malformed message is reported and becomes MalformedMessage.
  bool receive(std::chrono::milliseconds timeout, protocol::Header& header, bool connecting);
  void receive_one();                                 // waits for and handles one message
  void handle(const protocol::Header& header);        // a message from the coupler or a peer
  bool released_by_data(std::uint64_t window) const;  // false: that step waits for the coupler's advance
  bool ready(std::uint64_t window) const;             // has what its step in `window` needs
  void send_pending_ack();                            // the batch, in window order
  void start(std::uint64_t window);                   // makes that step's inputs readable
  void wait_for_bye();

  ConnectOptions options_;
  std::unique_ptr<transport::ClientTransport> transport_;
  transport::PayloadSink sink_;
  protocol::Welcome welcome_;
  std::map<std::string, std::uint32_t> field_ids_;
  // Data comes straight from the producers and may arrive before this
  // participant is ready for it: kept by (field, window) until its step.
  std::map<std::pair<std::uint32_t, std::uint64_t>, Slot> arrivals_;
  std::map<std::uint32_t, Slot> inbox_;  // what read() gives in the current window
  std::vector<std::vector<std::byte>> spare_buffers_;
  std::vector<std::byte> control_;   // payload of the coupler's message under way
  protocol::Header control_header_;  // the coupler's last message
  std::int64_t advanced_ = -1;       // last window the coupler sent an advance for
  bool got_bye_ = false;
  protocol::EndReport end_report_;     // the payload of this participant's bye
  std::uint64_t next_index_ = 0;       // the window of this participant's next step
  std::vector<std::int64_t> written_;  // payload bytes written in this window, by field id (-1: not written)
  // Acks of finished windows not sent yet (they go in batches, rate-limited).
  struct PendingAck {
    std::uint64_t window = 0;
    double time = 0;
    std::vector<std::int64_t> bytes;  // payload bytes written in it, by field id
  };
  std::vector<PendingAck> pending_acks_;
  std::chrono::steady_clock::time_point last_ack_sent_;
  Window current_;
  bool in_window_ = false;
  bool finished_ = false;
  bool failure_reported_ = false;  // fail() sent its report, or the coupler stopped the run
  std::chrono::steady_clock::time_point last_sent_;
};

}  // namespace pfc::client
