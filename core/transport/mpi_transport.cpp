// MPI transport: every program of the run is one application of a single MPMD
// `mpirun` (the coupler first). MPI_COMM_WORLD is split by MPI_APPNUM and the
// coupler holds one intercommunicator per participant (participant i is
// application i+1, in case-file order). Frames are MPI messages of one tag, so
// MPI's non-overtaking rule keeps them in order per connection.
#include <fmt/format.h>
#include <mpi.h>

#include <cstdlib>
#include <list>
#include <vector>

#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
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
  ~MpiSession() {
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owns && !finalised) MPI_Finalize();
  }
  bool owns = false;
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
    throw UserError("transport mpi: MPI_APPNUM is not set: start the run as one MPMD job with `pfc run CASE` "
                    "(mpirun -np 1 coupler : -np 1 participant ...)");
  return *appnum;
}

// World rank of the first process of each application, gathered over all processes.
std::vector<int> application_leaders(int& my_app, MPI_Comm& local) {
  my_app = my_appnum();
  int world_rank = 0, world_size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &world_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &world_size);
  std::vector<int> apps(world_size);
  MPI_Allgather(&my_app, 1, MPI_INT, apps.data(), 1, MPI_INT, MPI_COMM_WORLD);
  MPI_Comm_split(MPI_COMM_WORLD, my_app, world_rank, &local);
  int max_app = 0;
  for (int a : apps) max_app = std::max(max_app, a);
  std::vector<int> leaders(max_app + 1, -1);
  for (int r = world_size - 1; r >= 0; --r) leaders[apps[r]] = r;
  return leaders;
}

bool probe(MPI_Comm comm, MPI_Message& message, int& bytes) {
  int flag = 0;
  MPI_Status status;
  MPI_Improbe(MPI_ANY_SOURCE, kFrameTag, comm, &flag, &message, &status);
  if (!flag) return false;
  MPI_Get_count(&status, MPI_BYTE, &bytes);
  return true;
}

class MpiHub final : public HubTransport {
 public:
  explicit MpiHub(const HubOptions& options) {
    mpi_session();
    int app = 0;
    const auto leaders = application_leaders(app, local_);
    const int n = static_cast<int>(options.participants.size());
    if (app != 0) throw UserError("transport mpi: the coupler must be the first application of the MPMD job");
    if (static_cast<int>(leaders.size()) != n + 1)
      throw UserError(fmt::format("transport mpi: the MPMD job has {} applications besides the coupler, the case has {} "
                                  "participants; start it with `pfc run CASE`", leaders.size() - 1, n));
    for (int i = 0; i < n; ++i) {
      MPI_Comm inter;
      MPI_Intercomm_create(local_, 0, MPI_COMM_WORLD, leaders[i + 1], kConnectTagBase + i + 1, &inter);
      peers_.push_back(inter);
    }
  }
  ~MpiHub() override {
    flush(Milliseconds(5000));
    for (auto& c : peers_) MPI_Comm_free(&c);
    MPI_Comm_free(&local_);
  }

  std::string endpoint() const override { return "mpi"; }

  void send(int participant, const Frame& frame) override {
    progress();
    pending_.push_back({MPI_REQUEST_NULL, frame});
    MPI_Isend(frame.data(), static_cast<int>(frame.size()), MPI_BYTE, 0, kFrameTag, peers_.at(participant),
              &pending_.back().request);
  }

  bool receive(Milliseconds timeout, int& participant, Frame& frame) override {
    MPI_Message message;
    int bytes = 0;
    const std::size_t n = peers_.size();
    const bool got = wait_until(Clock::now() + timeout, [&] {
      progress();
      for (std::size_t k = 0; k < n; ++k) {
        const std::size_t i = (next_ + k) % n;  // round robin: no participant starves the others
        if (probe(peers_[i], message, bytes)) {
          participant = static_cast<int>(i);
          next_ = (i + 1) % n;
          return true;
        }
      }
      return false;
    });
    if (!got) return false;
    auto buffer = std::shared_ptr<std::byte[]>(new std::byte[bytes ? bytes : 1]);
    MPI_Mrecv(buffer.get(), bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);
    const std::byte* p = buffer.get();
    frame = Frame(std::shared_ptr<const void>(buffer, p), p, static_cast<std::size_t>(bytes));
    return true;
  }

  void flush(Milliseconds timeout) override {
    wait_until(Clock::now() + timeout, [&] {
      progress();
      return pending_.empty();
    });
  }

 private:
  struct Pending {
    MPI_Request request;
    Frame frame;  // keeps the bytes alive until MPI is done with them
  };
  void progress() {
    for (auto it = pending_.begin(); it != pending_.end();) {
      int done = 0;
      MPI_Test(&it->request, &done, MPI_STATUS_IGNORE);
      it = done ? pending_.erase(it) : std::next(it);
    }
  }

  MPI_Comm local_ = MPI_COMM_NULL;
  std::vector<MPI_Comm> peers_;
  std::list<Pending> pending_;
  std::size_t next_ = 0;
};

class MpiClient final : public ClientTransport {
 public:
  explicit MpiClient(const ClientOptions&) {
    mpi_session();
    int app = 0;
    const auto leaders = application_leaders(app, local_);
    if (app == 0) throw UserError("transport mpi: a participant cannot be the first application (the coupler's)");
    MPI_Intercomm_create(local_, 0, MPI_COMM_WORLD, leaders[0], kConnectTagBase + app, &coupler_);
  }
  ~MpiClient() override {
    MPI_Comm_free(&coupler_);
    MPI_Comm_free(&local_);
  }

  void send(const protocol::Header& header, const void* payload) override {
    std::byte head[protocol::kHeaderSize];
    protocol::encode_header(header, head);
    std::vector<MPI_Request> requests(1);
    MPI_Isend(head, protocol::kHeaderSize, MPI_BYTE, 0, kFrameTag, coupler_, &requests[0]);
    const auto* bytes = static_cast<const std::byte*>(payload);
    for (std::uint64_t offset = 0; offset < header.payload_bytes; offset += kChunkBytes) {
      const int n = static_cast<int>(std::min<std::uint64_t>(kChunkBytes, header.payload_bytes - offset));
      requests.emplace_back();
      MPI_Isend(const_cast<std::byte*>(bytes + offset), n, MPI_BYTE, 0, kFrameTag, coupler_, &requests.back());
    }
    // Sleep-polling rather than MPI_Waitall: Open MPI's blocking wait spins a core.
    wait_until(Clock::time_point::max(), [&] {
      int done = 0;
      MPI_Testall(static_cast<int>(requests.size()), requests.data(), &done, MPI_STATUSES_IGNORE);
      return done != 0;
    });
  }

  bool receive(Milliseconds timeout, protocol::Header& header, const PayloadSink& sink) override {
    MPI_Message message;
    int bytes = 0;
    if (!wait_until(Clock::now() + timeout, [&] { return probe(coupler_, message, bytes); })) return false;
    std::byte head[protocol::kHeaderSize];
    if (bytes != static_cast<int>(protocol::kHeaderSize)) {
      std::vector<std::byte> junk(static_cast<std::size_t>(std::max(bytes, 1)));
      MPI_Mrecv(junk.data(), bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);
      throw protocol::DecodeError(fmt::format("header frame of {} bytes, expected {}", bytes, protocol::kHeaderSize));
    }
    MPI_Mrecv(head, bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);
    header = protocol::decode_header(head, sizeof head);
    if (header.payload_bytes == 0) return true;
    std::byte* out = sink(header);
    for (std::uint64_t offset = 0; offset < header.payload_bytes;) {
      if (!wait_until(Clock::now() + std::chrono::seconds(60), [&] { return probe(coupler_, message, bytes); }))
        throw protocol::DecodeError(fmt::format("truncated message: payload stopped after {} of {} bytes", offset,
                                                header.payload_bytes));
      if (static_cast<std::uint64_t>(bytes) > header.payload_bytes - offset)
        throw protocol::DecodeError("payload chunks longer than the header announced");
      MPI_Mrecv(out + offset, bytes, MPI_BYTE, &message, MPI_STATUS_IGNORE);  // straight into the sink
      offset += static_cast<std::uint64_t>(bytes);
    }
    protocol::verify_payload_checksum(header, protocol::checksum(out, header.payload_bytes));
    return true;
  }

 private:
  MPI_Comm local_ = MPI_COMM_NULL;
  MPI_Comm coupler_ = MPI_COMM_NULL;
};

std::unique_ptr<HubTransport> make_hub(const HubOptions& options) { return std::make_unique<MpiHub>(options); }
std::unique_ptr<ClientTransport> make_client(const ClientOptions& options) {
  return std::make_unique<MpiClient>(options);
}

}  // namespace

TransportFactory mpi_transport_factory() {
  return {"mpi", "MPI: one MPMD mpirun job, an intercommunicator between the coupler and each participant",
          &make_hub, &make_client};
}

}  // namespace pfc::transport
