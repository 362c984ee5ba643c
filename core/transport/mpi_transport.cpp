// MPI transport: every program of the run is one application of a single MPMD
// `mpirun` (the coupler first). MPI_COMM_WORLD is split by MPI_APPNUM and the
// coupler holds one intercommunicator per participant (participant i is
// application i+1, in case-file order). Participants send their data straight
// to each other over a duplicate of MPI_COMM_WORLD (direct data paths). Frames
// are MPI messages of one tag, so MPI's non-overtaking rule keeps them in order
// per connection.
#include <fmt/format.h>
#include <mpi.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <tuple>
#include <vector>

#include "hub_frames.hpp"
#include "mpi_job_watch.hpp"
#include "mpi_pending_sends.hpp"
#include "mpi_trace_copies.hpp"
#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/transport/buffer_pool.hpp"
#include "pfc/transport/message_assembler.hpp"
#include "pfc/transport/mpi_settings.hpp"
#include "pfc/transport/transport_registry.hpp"
#include "pfc/transport/wait.hpp"

namespace pfc::transport {
namespace {

constexpr int kFrameTag = 7001;
constexpr int kConnectTagBase = 7100;
using Clock = std::chrono::steady_clock;

// MPI is initialised by the first transport that needs it and finalised at exit.
struct MpiSession {
  MpiSession() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (!initialised) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      owns = true;
    }
  }
  // Open MPI's MPI_Finalize waits for every process of the job. One that never
  // gets there (stuck in its solver) would hold the job forever: after a
  // failure the wait is bounded (mpi_job_watch.hpp).
  ~MpiSession() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (!owns || finalised) return;
    // `pfc run` stops the job after finalize_limit (mark_coupler_failed); this is for jobs started otherwise.
    if (finalize_limit.count() > 0) leave_job_if_finalize_waits(finalize_limit + std::chrono::seconds(10));
    MPI_Finalize();
  }
  bool owns = false;
  std::chrono::milliseconds finalize_limit{0};  // set when the run failed; 0: wait as long as MPI_Finalize takes
};
MpiSession& mpi_session() {
  static MpiSession session;
  return session;
}

int my_appnum() {
  int* appnum = nullptr;
  int flag = 0;
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_APPNUM, &appnum, &flag);
  if (!flag)
    throw UserError(
        "transport mpi: MPI_APPNUM is not set: start the run as one MPMD job with `pfc run CASE` "
        "(mpirun -np 1 coupler : -np 1 participant ...)");
  return *appnum;
}

// Who is where in the MPMD job, gathered over all processes (collective: the
// coupler and every participant build it in the same order at start).
struct JobLayout {
  int my_app = 0;
  MPI_Comm local = MPI_COMM_NULL;  // this application's processes
  MPI_Comm data = MPI_COMM_NULL;   // a duplicate of MPI_COMM_WORLD for participant-to-participant data
  std::vector<int> leaders;        // application -> world rank of its first process
  std::vector<int> app_of_rank;    // world rank -> application
};

JobLayout job_layout() {
  JobLayout j;
  j.my_app = my_appnum();
  int world_rank = 0, world_size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  j.app_of_rank.resize(world_size);
  MPI_Allgather(&j.my_app, 1, MPI_INT, j.app_of_rank.data(), 1, MPI_INT, MPI_COMM_WORLD);
  MPI_Comm_split(MPI_COMM_WORLD, j.my_app, world_rank, &j.local);
  MPI_Comm_dup(MPI_COMM_WORLD, &j.data);
  int max_app = 0;
  for (int a : j.app_of_rank) max_app = std::max(max_app, a);
  j.leaders.assign(max_app + 1, -1);
  for (int r = world_size - 1; r >= 0; --r) j.leaders[j.app_of_rank[r]] = r;
  return j;
}

bool probe(MPI_Comm comm, MPI_Message& message, int& bytes, int* source = nullptr, int tag = kFrameTag,
           int* got_tag = nullptr) {
  int flag = 0;
  MPI_Status status;
  MPI_Improbe(MPI_ANY_SOURCE, tag, comm, &flag, &message, &status);
  if (!flag) return false;
  MPI_Get_count(&status, MPI_BYTE, &bytes);
  if (source) *source = status.MPI_SOURCE;
  if (got_tag) *got_tag = status.MPI_TAG;
  return true;
}

// A frame's bytes: a pooled buffer for chunks (no fresh memory, no page faults),
// an exact allocation for anything larger (not sent by pfc, but accepted).
Frame receive_frame(MPI_Message& message, int bytes) {
  if (static_cast<std::size_t>(bytes) <= kChunkBytes) {
    std::shared_ptr<std::byte> buffer = chunk_pool().take();
    MPI_Mrecv(buffer.get(), bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);
    const std::byte* p = buffer.get();
    return Frame(std::shared_ptr<const void>(buffer, p), p, static_cast<std::size_t>(bytes));
  }
  auto buffer = std::shared_ptr<std::byte[]>(new std::byte[bytes]);
  MPI_Mrecv(buffer.get(), bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);
  const std::byte* p = buffer.get();
  return Frame(std::shared_ptr<const void>(buffer, p), p, static_cast<std::size_t>(bytes));
}

class MpiHub final : public HubTransport {
 public:
  explicit MpiHub(const HubOptions& options) {
    MpiStartWatchdog watchdog(options.config.connect_timeout, options.case_file, options.participants);
    mpi_session();
    timeout_ = options.config.timeout;
    job_ = job_layout();
    const int n = static_cast<int>(options.participants.size());
    if (job_.my_app != 0) throw UserError("transport mpi: the coupler must be the first application of the MPMD job");
    if (static_cast<int>(job_.leaders.size()) != n + 1)
      throw UserError(
          fmt::format("transport mpi: the MPMD job has {} applications besides the coupler, the case has {} "
                      "participants; start it with `pfc run CASE`",
                      job_.leaders.size() - 1, n));
    for (int i = 0; i < n; ++i) {
      watchdog.waiting_for(options.participants.at(static_cast<std::size_t>(i)), i + 1);
      MPI_Comm inter;
      MPI_Intercomm_create(job_.local, 0, MPI_COMM_WORLD, job_.leaders[i + 1], kConnectTagBase + i + 1, &inter);
      peers_.push_back(inter);
    }
    assembler_ = MessageAssembler::keeping_frames(options.participants.size());
  }
  ~MpiHub() override {
    flush(Milliseconds(5000));
    for (auto& c : peers_) MPI_Comm_free(&c);
    MPI_Comm_free(&job_.data);
    MPI_Comm_free(&job_.local);
  }

  std::string endpoint() const override { return "mpi"; }

  // After a failure the job's end is bounded like every other wait, by transport.timeout.
  void run_failed() override {
    mpi_session().finalize_limit = std::chrono::milliseconds(static_cast<long long>(std::max(timeout_, 1.0) * 1000));
    mark_coupler_failed();
  }

  void send(int participant, const protocol::Header& header, const void* payload) override {
    pending_.progress();
    for (const Frame& frame : frames_of_message(header, payload)) {
      MPI_Request request;
      MPI_Isend(frame.data(), static_cast<int>(frame.size()), MPI_BYTE, 0, kFrameTag, peers_.at(participant), &request);
      pending_.add(request, frame.owner(), frame.size());
    }
  }

  // Frames until one completes a message (or `timeout`): each participant's
  // frames go through the assembler in the order MPI matched them.
  bool receive(Milliseconds timeout, int& participant, HubMessage& message) override {
    const auto deadline = Clock::now() + timeout;
    for (;;) {
      Frame frame;
      const auto left = std::max(Milliseconds(0), std::chrono::duration_cast<Milliseconds>(deadline - Clock::now()));
      if (!next_frame(left, participant, frame)) return false;
      try {
        if (assembler_.arrived(static_cast<std::size_t>(participant), frame, message)) return true;
      } catch (const protocol::DecodeError& e) {
        throw MalformedMessage(participant, e.what());
      }
    }
  }

  void flush(Milliseconds timeout) override {
    wait_until(
        Clock::now() + timeout,
        [&] {
          pending_.progress();
          return pending_.empty();
        },
        kLazyWait);
  }

 private:
  // The coupler is off the data path: it polls lazily (kLazyWait) so that the
  // participants exchanging data keep the cores. Trace copies do not wait for
  // it either (MpiTraceCopies): they come in batches (tag kBatchTag), whose
  // frames are handed out one by one, in order, before anything later from
  // that participant (MPI matches one sender's messages in order across tags).
  bool next_frame(Milliseconds timeout, int& participant, Frame& frame) {
    if (!batched_.empty()) {
      std::tie(participant, frame) = batched_.front();
      batched_.pop_front();
      return true;
    }
    MPI_Message message;
    int bytes = 0, tag = 0;
    const std::size_t n = peers_.size();
    const WaitPolicy policy = Clock::now() < eager_until_ ? kEagerWait : kLazyWait;
    const bool got = wait_until(
        Clock::now() + timeout,
        [&] {
          pending_.progress();
          for (std::size_t k = 0; k < n; ++k) {
            const std::size_t i = (next_ + k) % n;  // round robin: no participant starves the others
            if (probe(peers_[i], message, bytes, nullptr, MPI_ANY_TAG, &tag)) {
              participant = static_cast<int>(i);
              next_ = (i + 1) % n;
              return true;
            }
          }
          return false;
        },
        policy);
    if (!got) return false;
    frame = receive_frame(message, bytes);
    // A header alone or a chunk: a large trace copy, whose producer waits until
    // it is taken. Poll actively while they come.
    if (tag != kBatchTag && (bytes == static_cast<int>(protocol::kHeaderSize) || bytes > kEagerFrameBytes))
      eager_until_ = Clock::now() + kEagerPeriod;
    if (tag != kBatchTag) return true;
    std::vector<Frame> frames;
    try {
      frames = split_trace_batch(frame);
    } catch (const protocol::DecodeError& e) {
      throw MalformedMessage(participant, fmt::format("a malformed batch of trace copies: {}", e.what()));
    }
    for (Frame& f : frames) batched_.emplace_back(participant, std::move(f));
    if (batched_.empty()) return next_frame(timeout, participant, frame);  // an empty batch: nothing to hand out
    std::tie(participant, frame) = batched_.front();
    batched_.pop_front();
    return true;
  }

  // Polling while large trace copies come: no sleeps, sched_yield between polls.
  static constexpr WaitPolicy kEagerWait{std::chrono::microseconds(0), std::chrono::microseconds(5000),
                                         std::chrono::microseconds(5)};
  static constexpr auto kEagerPeriod = std::chrono::milliseconds(20);
  static constexpr int kEagerFrameBytes = 4096;  // larger frames are chunks of a large copy
  Clock::time_point eager_until_{};
  double timeout_ = 30;  // [s] transport.timeout: bounds the job's end after a failure (run_failed)
  JobLayout job_;
  std::deque<std::pair<int, Frame>> batched_;  // frames of received trace batches, not handed out yet
  std::vector<MPI_Comm> peers_;
  MpiPendingSends pending_;
  std::size_t next_ = 0;
  MessageAssembler assembler_ = MessageAssembler::keeping_frames(0);  // sized in the constructor
};

// A participant: an intercommunicator to the coupler, and the job's data
// communicator (a duplicate of MPI_COMM_WORLD) to its peers' first processes.
class MpiClient final : public ClientTransport {
 public:
  explicit MpiClient(const ClientOptions& options) : name_(options.participant), assembler_({}) {
    mark_mpi_started(name_);
    mpi_session();
    job_ = job_layout();
    if (job_.my_app == 0)
      throw UserError("transport mpi: a participant cannot be the first application (the coupler's)");
    MPI_Intercomm_create(job_.local, 0, MPI_COMM_WORLD, job_.leaders[0], kConnectTagBase + job_.my_app, &coupler_);
    participants_ = job_.leaders.size() - 1;
    std::vector<std::uint16_t> senders;
    for (std::size_t i = 0; i < participants_; ++i) senders.push_back(static_cast<std::uint16_t>(i));
    senders.push_back(protocol::kCoupler);
    assembler_ = MessageAssembler(senders);
    copies_ = std::make_unique<MpiTraceCopies>(coupler_);
  }
  ~MpiClient() override {
    // A healthy coupler takes them within milliseconds (it reads everything up
    // to each bye); after a failure it may be gone, and the wait is bounded.
    if (!copies_->finish(std::chrono::milliseconds(2000)))
      spdlog::warn("participant '{}': the coupler did not take its last trace copies within 2 s", name_);
    copies_.reset();
    MPI_Comm_free(&coupler_);
    MPI_Comm_free(&job_.data);
    MPI_Comm_free(&job_.local);
  }

  std::string data_endpoint() const override { return {}; }

  void connect_peers(std::uint16_t self, const std::vector<PeerAddress>& peers) override {
    // Participant i is application i + 1: nothing to connect.
    if (self + 1 != job_.my_app || peers.size() != participants_)
      throw UserError(
          fmt::format("participant '{}': the coupler says it is participant {} of {}, but it runs as "
                      "application {} of an MPMD job with {} participants; start it with `pfc run CASE`",
                      name_, self, peers.size(), job_.my_app, participants_));
    peers_connected_ = true;
  }

  // Trace copies still in the batch go first: the coupler must have them before
  // the ack that completes their window.
  void send(const protocol::Header& header, const void* payload) override {
    copies_->ship();
    std::vector<MPI_Request> requests;
    std::vector<std::byte> head;
    post(header, head, payload, coupler_, 0, requests);
    wait_all(requests);
  }

  // The data goes straight to the consumers. A trace copy of a payload that
  // travels in the header's frame goes into copies_' batch (MpiTraceCopies),
  // without waiting for the coupler; a larger copy goes with the data's chunks
  // and this participant goes on once the coupler has taken it (it polls
  // actively while such copies come, MpiHub::receive): copying it aside
  // instead would cost a copy of the whole array.
  //
  // A payload in chunks goes with a checksum trailer: each chunk is hashed just
  // before it is posted, so the receiver's copy (over shared memory the
  // receiver does the copying) reads it from cache while this process hashes
  // the next one; the trailer follows the last chunk.
  void send_data(const protocol::Header& header_in, const void* payload, const std::vector<int>& consumers,
                 bool copy_to_coupler) override {
    protocol::Header header = header_in;
    if (header.payload_bytes <= kInlineBytes) {
      if (copy_to_coupler) {
        protocol::Header h = header;
        h.receiver = protocol::kCoupler;
        copies_->add(h, payload);
      }
      protocol::checksum_in_header(header, payload);
      // Frames and requests reuse this object's buffers: no allocation per
      // small exchange, whose MPI part is a few microseconds (docs/benchmarks.md, section "Why the transports are built
      // as they are").
      inline_frames_.resize(std::max(inline_frames_.size(), consumers.size()));
      inline_requests_.clear();
      for (std::size_t i = 0; i < consumers.size(); ++i) {
        protocol::Header h = header;
        h.receiver = static_cast<std::uint16_t>(consumers[i]);
        post(h, inline_frames_[i], payload, job_.data, job_.leaders.at(consumers[i] + 1), inline_requests_);
      }
      wait_all(inline_requests_);
      return;
    }
    protocol::checksum_in_trailer(header);
    std::vector<MPI_Request> requests;
    struct Receiver {
      MPI_Comm comm;
      int rank;
      std::uint16_t index;  // header.receiver
      std::size_t chunk_bytes;
      std::array<std::byte, protocol::kHeaderSize> head{};
    };
    std::vector<Receiver> to;
    if (copy_to_coupler) {
      copies_->ship();                                               // earlier copies first
      to.push_back({coupler_, 0, protocol::kCoupler, kChunkBytes});  // the block size of the coupler's pool
    }
    for (int c : consumers)
      to.push_back({job_.data, job_.leaders.at(c + 1), static_cast<std::uint16_t>(c), kPeerChunkBytes});
    for (Receiver& r : to) {
      protocol::Header h = header;
      h.receiver = r.index;
      protocol::encode_header(h, r.head.data());
      requests.emplace_back();
      MPI_Isend(r.head.data(), protocol::kHeaderSize, MPI_BYTE, r.rank, kFrameTag, r.comm, &requests.back());
    }
    protocol::PayloadHasher hasher;
    const auto* bytes = static_cast<const std::byte*>(payload);
    const std::uint64_t total = header.payload_bytes;
    std::vector<std::pair<std::uint64_t, std::size_t>> posted;  // (end offset, request) of each chunk, in order
    std::size_t oldest = 0;                                     // first of them not known to be done
    // While the receivers copy: a receiver hashes a payload this large on its
    // HashWorker, and sleeping here leaves this core to that thread. Not with a
    // trace copy: the coupler takes it in 1 MiB chunks, and noticing each one
    // late costs more than the sleeps save (docs/benchmarks.md, section "Why the transports are built as they are").
    const WaitPolicy while_receivers_copy =
        total >= kBackgroundHashBytes && !copy_to_coupler ? kCopiedByReceiverWait : WaitPolicy{};
    for (std::uint64_t offset = 0; offset < total; offset += kChunkBytes) {
      // Hash at most kHashAhead beyond what the receivers have taken: they
      // then copy each chunk from cache soon after its hash, rather than from
      // memory while this process streams further ahead (two streams through
      // memory at once slow the copy; docs/benchmarks.md, section "Why the transports are built as they are").
      Backoff backoff(while_receivers_copy);
      while (oldest < posted.size() && posted[oldest].first + kHashAhead <= offset) {
        int flag = 0;
        MPI_Test(&requests[posted[oldest].second], &flag, MPI_STATUS_IGNORE);
        if (flag) {
          ++oldest;
          backoff.progressed();
        } else {
          backoff.idle();
        }
      }
      const std::uint64_t end = std::min<std::uint64_t>(offset + kChunkBytes, total);
      hasher.update(bytes + offset, end - offset);
      for (const Receiver& r : to) {
        // Post every chunk of this receiver that ends within the bytes hashed so far.
        if (end % r.chunk_bytes != 0 && end != total) continue;
        const std::uint64_t begin = end == total ? (total - 1) / r.chunk_bytes * r.chunk_bytes : end - r.chunk_bytes;
        requests.emplace_back();
        MPI_Isend(const_cast<std::byte*>(bytes + begin), static_cast<int>(end - begin), MPI_BYTE, r.rank, kFrameTag,
                  r.comm, &requests.back());
        posted.emplace_back(end, requests.size() - 1);
      }
      int flag = 0;  // progress: Open MPI moves the rendezvous of earlier chunks only inside MPI calls
      MPI_Testall(static_cast<int>(requests.size()), requests.data(), &flag, MPI_STATUSES_IGNORE);
    }
    std::array<std::byte, protocol::kTrailerSize> trailer;
    protocol::encode_trailer(hasher.digest(), trailer.data());
    for (const Receiver& r : to) {
      requests.emplace_back();
      MPI_Isend(trailer.data(), protocol::kTrailerSize, MPI_BYTE, r.rank, kFrameTag, r.comm, &requests.back());
    }
    wait_all(requests, while_receivers_copy);
  }

  bool receive(Milliseconds timeout, protocol::Header& header, const PayloadSink& sink) override {
    copies_->progress();
    const auto deadline = Clock::now() + timeout;
    Backoff backoff;
    auto idle_since = Clock::now();
    for (;;) {
      MPI_Message message;
      int bytes = 0, rank = 0;
      // The peers' data first (a message's chunks come one after the other); the
      // coupler, which sends rarely, when no data is coming in. Peers' data waits
      // in MPI until the welcome was handled (connect_peers).
      if (peers_connected_ && probe(job_.data, message, bytes, &rank)) {
        const int source = job_.app_of_rank.at(rank) - 1;
        PFC_ASSERT(source >= 0, "participant '{}': data from the coupler's rank {}", name_, rank);
        if (take(static_cast<std::size_t>(source), message, bytes, sink, header)) return true;
        backoff.progressed();
        idle_since = Clock::now();
        continue;
      }
      // The coupler sends rarely: looked at on every 8th poll while data is awaited.
      if ((++polls_ & 7) == 0 && probe(coupler_, message, bytes)) {
        if (take(participants_, message, bytes, sink, header)) return true;
        backoff.progressed();
        idle_since = Clock::now();
        continue;
      }
      const auto now = Clock::now();
      if (now >= deadline) return false;
      // Waiting longer than a quick exchange takes: the trace copies go now
      // rather than with the next ack (a crash meanwhile would lose them).
      if (now - idle_since > kShipAfterIdle) copies_->ship();
      backoff.idle();
    }
  }

 private:
  bool take(std::size_t source, MPI_Message& message, int bytes, const PayloadSink& sink, protocol::Header& header) {
    std::byte* to = nullptr;
    try {
      to = assembler_.place(source, static_cast<std::size_t>(bytes));
    } catch (...) {
      std::vector<std::byte> junk(static_cast<std::size_t>(std::max(bytes, 1)));
      MPI_Mrecv(junk.data(), bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);
      throw;
    }
    MPI_Mrecv(to, bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);  // straight into the sink
    return assembler_.arrived(source, static_cast<std::size_t>(bytes), sink, header);
  }

  // The first frame of a message: the header, with the payload when it is at
  // most kInlineBytes.
  static void first_frame(const protocol::Header& header, const void* payload, std::vector<std::byte>& frame) {
    const bool inline_payload = header.payload_bytes <= kInlineBytes;
    frame.resize(protocol::kHeaderSize + (inline_payload ? header.payload_bytes : 0));
    protocol::encode_header(header, frame.data());
    if (inline_payload && header.payload_bytes)
      std::memcpy(frame.data() + protocol::kHeaderSize, payload, header.payload_bytes);
  }

  // Posts the message to `rank` of `comm`: the first frame, then the chunks of a
  // larger payload straight from `payload`. `head` holds the first frame until
  // the requests are done.
  static void post(const protocol::Header& header, std::vector<std::byte>& head, const void* payload, MPI_Comm comm,
                   int rank, std::vector<MPI_Request>& requests) {
    first_frame(header, payload, head);
    requests.emplace_back();
    MPI_Isend(head.data(), static_cast<int>(head.size()), MPI_BYTE, rank, kFrameTag, comm, &requests.back());
    if (header.payload_bytes <= kInlineBytes) return;
    const auto* bytes = static_cast<const std::byte*>(payload);
    for (std::uint64_t offset = 0; offset < header.payload_bytes; offset += kChunkBytes) {
      const int n = static_cast<int>(std::min<std::uint64_t>(kChunkBytes, header.payload_bytes - offset));
      requests.emplace_back();
      MPI_Isend(const_cast<std::byte*>(bytes + offset), n, MPI_BYTE, rank, kFrameTag, comm, &requests.back());
    }
  }

  // Chunks of a payload to a peer: each is one rendezvous (the receiver pins
  // and copies it), so fewer, larger ones than ZeroMQ's frames; 4 MiB is the
  // best size measured (docs/benchmarks.md, section "Why the transports are
  // built as they are"). The coupler's copies keep kChunkBytes, the block size of the pool it receives into.
  static constexpr std::size_t kPeerChunkBytes = std::size_t{4} << 20;
  static constexpr std::size_t kHashAhead = 2 * kPeerChunkBytes;  // send_data: hashed but not yet taken
  static constexpr auto kShipAfterIdle = std::chrono::microseconds(50);
  static_assert(kPeerChunkBytes % kChunkBytes == 0);

  // Polling with a backoff rather than MPI_Waitall: Open MPI's blocking wait
  // spins a core. Each completed request counts as progress, so that a large
  // message's chunks keep going at spinning speed (the backoff's sleeps would
  // hold back the rendezvous of the next chunk).
  void wait_all(std::vector<MPI_Request>& requests, WaitPolicy policy = {}) {
    Backoff backoff(policy);
    std::vector<int>& done = wait_indices_;
    done.resize(requests.size());
    int left = static_cast<int>(requests.size());
    for (std::size_t i = 0; i < requests.size(); ++i)
      if (requests[i] == MPI_REQUEST_NULL) --left;
    while (left > 0) {
      int count = 0;
      MPI_Testsome(static_cast<int>(requests.size()), requests.data(), &count, done.data(), MPI_STATUSES_IGNORE);
      if (count == MPI_UNDEFINED) return;  // all inactive
      if (count > 0) {
        left -= count;
        backoff.progressed();
      } else {
        backoff.idle();
      }
    }
  }

  std::string name_;
  JobLayout job_;
  MPI_Comm coupler_ = MPI_COMM_NULL;
  std::size_t participants_ = 0;  // the coupler's source index in assembler_
  MessageAssembler assembler_;
  std::unique_ptr<MpiTraceCopies> copies_;
  std::vector<std::vector<std::byte>> inline_frames_;  // send_data's frames with their payload, reused
  std::vector<MPI_Request> inline_requests_;
  std::vector<int> wait_indices_;  // wait_all's MPI_Testsome output, reused
  unsigned polls_ = 0;
  bool peers_connected_ = false;
};

std::unique_ptr<HubTransport> make_hub(const HubOptions& options) { return std::make_unique<MpiHub>(options); }
std::unique_ptr<ClientTransport> make_client(const ClientOptions& options) {
  return std::make_unique<MpiClient>(options);
}

std::shared_ptr<const TransportSettings> read_settings(TransportSection& keys) {
  auto settings = std::make_shared<MpiSettings>();
  if (auto v = keys.text_list("mpirun_args", "a list of mpirun arguments, e.g. [--oversubscribe]"))
    settings->mpirun_args = *v;
  return settings;
}

}  // namespace

int launch_mpi(const LaunchRequest& request);  // mpi_launch.cpp

TransportFactory mpi_transport_factory() {
  return {"mpi",
          "MPI: one MPMD mpirun job, an intercommunicator between the coupler and each participant, "
          "participant-to-participant data over a duplicate of MPI_COMM_WORLD",
          &make_hub,
          &make_client,
          {"mpirun_args"},
          &read_settings,
          &launch_mpi};
}

}  // namespace pfc::transport
