// bench_sync_point: what one sync point costs through pfc, next to the bare
// transport and a plain memcpy of the same bytes, measured in the same run.
// It prints figures (a table and PASS/MISS against the targets); it is not a test.
//
//   bench_sync_point            full run (~3 min on 2 cores)
//   bench_sync_point --quick    sub-minute run, fewer repetitions
//
// What is measured (docs/benchmarks.md):
//  * pfc: the real coupler (pfc::coupler::Coupler on a HubTransport from the
//    registry) with a generated case file, and two participants using the real
//    client API (pfc::client::Participant): `a` offers x and needs y, `b` offers y
//    and needs x, scheme serial_staggered order [a, b]. In every window a writes
//    x, b reads x and writes it back as y, a reads y in the next window. The time
//    between two returns of a's next_window() is one sync point = one round trip
//    a -> coupler -> b -> coupler -> a, including advance/ack messages, checksums
//    and, when on, the trace. zmq: coupler in this process, participants are
//    child processes (as `pfc run` does). mpi: one MPMD mpirun whose first
//    application is this program in `serve` mode (as `pfc run` does with `pfc serve`).
//  * raw: a bare ping-pong of the same bytes between two processes: ZeroMQ PAIR
//    sockets (separate 1 MiB frames, buffers reused: copied in on send, received
//    straight into the array) on the same ipc/tcp endpoint kind, or
//    MPI_Send/MPI_Recv of the whole array under `mpirun -np 2`.
//  * each measurement is repeated in rounds (3; 1 with --quick) spread over the
//    run; the table shows the round with the lowest median.
//  * memcpy: one process copying the same bytes between two warm buffers.
// The program starts itself in hidden modes (participant, serve, raw-zmq-echo,
// raw-mpi) for the other processes.
#include <benchmark/benchmark.h>
#include <fcntl.h>
#include <fmt/format.h>
#include <mpi.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <string>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "pfc/client/participant.hpp"
#include "pfc/core/case_config.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/coupler/coupler.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/trace/trace_writer.hpp"
#include "pfc/transport/child_processes.hpp"
#include "pfc/transport/frame.hpp"
#include "pfc/transport/frame_memory.hpp"
#include "pfc/transport/transport_registry.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// ---------------------------------------------------------------------------
// The plan: segments of windows (round trips) of one array size each.

struct Plan {
  std::vector<std::uint64_t> sizes;  // doubles per array
  std::vector<int> windows;          // round trips per size, the first `warmup` not measured
  int warmup = 2;

  std::uint64_t total() const { return std::accumulate(windows.begin(), windows.end(), std::uint64_t{0}); }
  std::uint64_t max_size() const { return *std::max_element(sizes.begin(), sizes.end()); }
  std::uint64_t start_of(std::size_t segment) const {
    return std::accumulate(windows.begin(), windows.begin() + segment, std::uint64_t{0});
  }
  // Array size of window k; past the plan (the trailing window): the last size.
  std::uint64_t size_at(std::uint64_t k) const {
    for (std::size_t s = 0; s < sizes.size(); ++s) {
      if (k < static_cast<std::uint64_t>(windows[s])) return sizes[s];
      k -= windows[s];
    }
    return sizes.back();
  }
  std::vector<std::string> args() const {
    std::string s, w;
    for (std::size_t i = 0; i < sizes.size(); ++i) {
      s += (i ? "," : "") + std::to_string(sizes[i]);
      w += (i ? "," : "") + std::to_string(windows[i]);
    }
    return {"--sizes", s, "--windows", w, "--warmup", std::to_string(warmup)};
  }
  void add_options(CLI::App* app) {
    app->add_option("--sizes", sizes)->delimiter(',')->required();
    app->add_option("--windows", windows)->delimiter(',')->required();
    app->add_option("--warmup", warmup);
  }
};

struct Stats {
  double median_us = 0, mean_us = 0, min_us = 0;
  int n = 0;
};

Stats stats_of(std::vector<double> us) {
  Stats s;
  if (us.empty()) return s;
  std::sort(us.begin(), us.end());
  s.n = static_cast<int>(us.size());
  s.median_us = us.size() % 2 ? us[us.size() / 2] : 0.5 * (us[us.size() / 2 - 1] + us[us.size() / 2]);
  s.mean_us = std::accumulate(us.begin(), us.end(), 0.0) / us.size();
  s.min_us = us.front();
  return s;
}

using Results = std::map<std::uint64_t, Stats>;  // doubles -> round trip

void write_results(const std::string& path, const Results& r) {
  std::ofstream out(path);
  for (const auto& [n, s] : r)
    out << n << ' ' << s.median_us << ' ' << s.mean_us << ' ' << s.min_us << ' ' << s.n << '\n';
  if (!out) throw pfc::UserError("cannot write " + path);
}

Results read_results(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw pfc::UserError("no results in " + path + " (the measuring process failed; see the logs next to it)");
  Results r;
  std::uint64_t n;
  Stats s;
  while (in >> n >> s.median_us >> s.mean_us >> s.min_us >> s.n) r[n] = s;
  return r;
}

// Per-segment statistics of round trips from time stamps: interval k = stamp[k+1] - stamp[k].
Results segment_stats(const Plan& plan, const std::vector<Clock::time_point>& stamps) {
  Results r;
  for (std::size_t s = 0; s < plan.sizes.size(); ++s) {
    const std::uint64_t start = plan.start_of(s);
    std::vector<double> us;
    for (std::uint64_t k = start + plan.warmup; k < start + plan.windows[s] && k + 1 < stamps.size(); ++k)
      us.push_back(std::chrono::duration<double, std::micro>(stamps[k + 1] - stamps[k]).count());
    r[plan.sizes[s]] = stats_of(us);
  }
  return r;
}

// ---------------------------------------------------------------------------
// Processes

// The program the other processes run. The driver copies itself into its work
// folder first, so a rebuild during the run (other people build on this machine)
// cannot swap or delete the binary under it.
// Where traces go (the traced runs and the trace-writer probe): the work folder
// in /tmp by default, i.e. the disk; --trace-dir /dev/shm measures pfc's own
// cost without the disk's (a traced 1e7 run writes GBs, more than the page
// cache keeps dirty, and writing then runs at the disk's speed).
std::string& trace_dir_storage() {
  static std::string dir;
  return dir;
}

std::string& self_path_storage() {
  static std::string path;
  return path;
}
std::string self_path() {
  if (self_path_storage().empty()) self_path_storage() = fs::read_symlink("/proc/self/exe").string();
  return self_path_storage();
}

pid_t spawn(const std::vector<std::string>& args, const std::string& log_file) {
  const int log = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw pfc::UserError("cannot create " + log_file);
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) throw pfc::UserError("fork failed");
  if (pid == 0) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    ::dup2(log, 1);
    ::dup2(log, 2);
    ::execvp(argv[0], argv.data());
    dprintf(2, "cannot execute %s: %s\n", argv[0], std::strerror(errno));
    ::_exit(127);
  }
  ::close(log);
  return pid;
}

int wait_for(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string tail_of(const std::string& path, std::size_t bytes = 1500) {
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return text.substr(text.size() > bytes ? text.size() - bytes : 0);
}

std::vector<std::string> mpirun_prefix() {
  std::vector<std::string> cmd{"mpirun"};
  if (::geteuid() == 0) cmd.push_back("--allow-run-as-root");
  for (const char* a : {"--oversubscribe", "--bind-to", "none", "--mca", "mpi_yield_when_idle", "1"}) cmd.push_back(a);
  return cmd;
}

void run_checked(const std::vector<std::string>& cmd, const std::string& log, const std::string& what) {
  const int code = wait_for(spawn(cmd, log));
  if (code != 0)
    throw pfc::UserError(fmt::format("{} failed (exit code {}); {} ends with:\n{}", what, code, log, tail_of(log)));
}

// ---------------------------------------------------------------------------
// Raw ZeroMQ: PAIR ping-pong of the array as separate frames of 1 MiB (as pfc
// sends them; one multipart message of 80 parts measured 5-8x slower here),
// buffers reused: copied in on send, received straight into the array.

void send_frames(zmq::socket_t& s, const std::byte* data, std::size_t bytes) {
  for (std::size_t off = 0; off < bytes; off += pfc::transport::kChunkBytes) {
    const std::size_t n = std::min(pfc::transport::kChunkBytes, bytes - off);
    s.send(zmq::const_buffer(data + off, n), zmq::send_flags::none);
  }
}

void receive_frames(zmq::socket_t& s, std::byte* data, std::size_t bytes) {
  for (std::size_t off = 0; off < bytes;) {
    const auto r = s.recv(zmq::mutable_buffer(data + off, bytes - off), zmq::recv_flags::none);
    if (!r) throw pfc::UserError("raw zmq: nothing received for 60 s (the other process failed?)");
    if (r->truncated()) throw pfc::UserError("raw zmq: more bytes than expected");
    off += r->size;
  }
}

int raw_zmq_echo_main(const std::string& endpoint, const Plan& plan) {
  zmq::context_t context(1);
  zmq::socket_t s(context, zmq::socket_type::pair);
  s.set(zmq::sockopt::linger, 1000);
  s.set(zmq::sockopt::rcvtimeo, 60000);
  s.connect(endpoint);
  std::vector<std::byte> buffer(plan.max_size() * sizeof(double));
  for (std::size_t seg = 0; seg < plan.sizes.size(); ++seg)
    for (int k = 0; k < plan.windows[seg]; ++k) {
      receive_frames(s, buffer.data(), plan.sizes[seg] * sizeof(double));
      send_frames(s, buffer.data(), plan.sizes[seg] * sizeof(double));
    }
  return 0;
}

Results raw_zmq(const Plan& plan, const std::string& protocol, const std::string& dir) {
  zmq::context_t context(1);
  zmq::socket_t s(context, zmq::socket_type::pair);
  s.set(zmq::sockopt::linger, 1000);
  s.set(zmq::sockopt::rcvtimeo, 60000);
  s.bind(protocol == "tcp" ? std::string("tcp://127.0.0.1:*") : "ipc://" + dir + "/raw.ipc");
  const std::string endpoint = s.get(zmq::sockopt::last_endpoint);
  const std::string log = dir + "/raw-zmq-" + protocol + ".log";
  std::vector<std::string> cmd{self_path(), "raw-zmq-echo", "--endpoint", endpoint};
  for (const auto& a : plan.args()) cmd.push_back(a);
  const pid_t child = spawn(cmd, log);
  std::vector<double> out(plan.max_size()), in(plan.max_size());
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = 0.5 + static_cast<double>(i);
  Results r;
  for (std::size_t seg = 0; seg < plan.sizes.size(); ++seg) {
    const std::size_t bytes = plan.sizes[seg] * sizeof(double);
    std::vector<double> us;
    for (int k = 0; k < plan.windows[seg]; ++k) {
      out[0] = k;
      const auto t0 = Clock::now();
      send_frames(s, reinterpret_cast<const std::byte*>(out.data()), bytes);
      receive_frames(s, reinterpret_cast<std::byte*>(in.data()), bytes);
      const auto t1 = Clock::now();
      if (k == 0 && std::memcmp(in.data(), out.data(), bytes) != 0)
        throw pfc::UserError("raw zmq: the echo differs from what was sent");
      if (k >= plan.warmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    }
    r[plan.sizes[seg]] = stats_of(us);
  }
  if (const int code = wait_for(child); code != 0)
    throw pfc::UserError(fmt::format("raw zmq echo exited with {}: {}", code, tail_of(log)));
  return r;
}

// ---------------------------------------------------------------------------
// Raw MPI: MPI_Send/MPI_Recv ping-pong of the whole array between ranks 0 and 1.

int raw_mpi_main(const Plan& plan, const std::string& out_file) {
  MPI_Init(nullptr, nullptr);
  int rank = 0, size = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (size != 2) {
    std::fprintf(stderr, "raw-mpi needs exactly 2 ranks\n");
    MPI_Abort(MPI_COMM_WORLD, 2);
  }
  std::vector<double> buffer(plan.max_size()), sent(plan.max_size());
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = 0.5 + static_cast<double>(i);
  Results r;
  for (std::size_t seg = 0; seg < plan.sizes.size(); ++seg) {
    const int bytes = static_cast<int>(plan.sizes[seg] * sizeof(double));
    std::vector<double> us;
    MPI_Barrier(MPI_COMM_WORLD);
    for (int k = 0; k < plan.windows[seg]; ++k) {
      if (rank == 0) {
        sent[0] = k;
        const auto t0 = Clock::now();
        MPI_Send(sent.data(), bytes, MPI_BYTE, 1, 1, MPI_COMM_WORLD);
        MPI_Recv(buffer.data(), bytes, MPI_BYTE, 1, 2, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        const auto t1 = Clock::now();
        if (k == 0 && std::memcmp(buffer.data(), sent.data(), bytes) != 0) {
          std::fprintf(stderr, "raw mpi: the echo differs from what was sent\n");
          MPI_Abort(MPI_COMM_WORLD, 3);
        }
        if (k >= plan.warmup) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      } else {
        MPI_Recv(buffer.data(), bytes, MPI_BYTE, 0, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        MPI_Send(buffer.data(), bytes, MPI_BYTE, 0, 2, MPI_COMM_WORLD);
      }
    }
    r[plan.sizes[seg]] = stats_of(us);
  }
  if (rank == 0) write_results(out_file, r);
  MPI_Finalize();
  return 0;
}

Results raw_mpi(const Plan& plan, const std::string& dir) {
  const std::string out = dir + "/raw-mpi.txt", log = dir + "/raw-mpi.log";
  auto cmd = mpirun_prefix();
  for (const char* a : {"-np", "2"}) cmd.push_back(a);
  cmd.push_back(self_path());
  cmd.push_back("raw-mpi");
  for (const auto& a : plan.args()) cmd.push_back(a);
  cmd.push_back("--out");
  cmd.push_back(out);
  run_checked(cmd, log, "raw MPI ping-pong (mpirun -np 2)");
  return read_results(out);
}

// ---------------------------------------------------------------------------
// memcpy: the limit.

Results memcpy_figures(const Plan& plan, int samples) {
  Results r;
  for (const std::uint64_t n : plan.sizes) {
    const std::size_t bytes = n * sizeof(double);
    std::vector<double> src(n, 1.0), dst(n, 2.0);
    const int inner = static_cast<int>(std::max<std::size_t>(1, (std::size_t{8} << 20) / bytes));
    std::vector<double> us;
    for (int s = 0; s < samples + 1; ++s) {
      const auto t0 = Clock::now();
      for (int i = 0; i < inner; ++i) {
        benchmark::DoNotOptimize(src.data());
        std::memcpy(dst.data(), src.data(), bytes);
        benchmark::ClobberMemory();
      }
      const auto t1 = Clock::now();
      if (s > 0) us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / inner);
    }
    r[n] = stats_of(us);  // time of one copy of `bytes`
  }
  return r;
}

// The trace writer alone: what recording one window (x and y, in 1 MiB pieces as
// the coupler hands them over, then flush()) costs, next to write(2) of the same
// bytes to a file in the same folder (the disk limit, page cache included).

struct TraceFigures {
  Stats trace;     // one window: two messages of n doubles + flush
  Stats write;     // write(2) of the same bytes
  Stats checksum;  // XXH3-64 of one array (pfc computes it 3 times per direction: sender, coupler, receiver)
};

std::map<std::uint64_t, TraceFigures> trace_writer_figures(const Plan& plan, const std::string& dir) {
  std::map<std::uint64_t, TraceFigures> r;
  std::vector<double> data(plan.max_size());
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = 0.5 + static_cast<double>(i);
  const std::string path = dir + "/trace-probe.h5", raw_path = dir + "/write-probe.bin";
  for (std::size_t seg = 0; seg < plan.sizes.size(); ++seg) {
    const std::uint64_t n = plan.sizes[seg];
    const std::size_t bytes = n * sizeof(double);
    const int windows = std::max(plan.windows[seg] / 2, plan.warmup + 3);
    std::vector<double> trace_us, write_us;
    {
      pfc::trace::TraceMetadata meta;
      meta.case_name = "trace-probe";
      meta.case_hash = "0000000000000000";
      meta.participants = {"a", "b"};
      meta.fields = {"x", "y"};
      meta.window = 1e-3;
      pfc::trace::TraceWriter writer(path, meta);
      if (std::getenv("PFC_BENCH_PROBE_WELCOME")) {  // as in a run: the welcome messages' text comes first
        const std::string text(std::atoi(std::getenv("PFC_BENCH_PROBE_WELCOME")), 'w');
        pfc::protocol::Header h;
        h.kind = pfc::protocol::MessageKind::welcome;
        pfc::protocol::describe_payload(h, pfc::protocol::ElementType::u8, {text.size()}, text.data());
        writer.record(h, text.data());
      }
      for (int k = 0; k < windows; ++k) {
        const auto t0 = Clock::now();
        for (int field = 0; field < 2; ++field) {
          pfc::protocol::Header h;
          h.kind = pfc::protocol::MessageKind::data;
          h.sender = static_cast<std::uint16_t>(field);
          h.receiver = static_cast<std::uint16_t>(1 - field);
          h.field = static_cast<std::uint32_t>(field);
          h.sync_point = static_cast<std::uint64_t>(k);
          pfc::protocol::describe_payload(h, pfc::protocol::ElementType::f64, {n}, data.data());
          writer.begin_message(h);
          const auto* p = reinterpret_cast<const std::byte*>(data.data());
          for (std::size_t off = 0; off < bytes; off += pfc::transport::kChunkBytes)
            writer.append_payload(p + off, std::min(pfc::transport::kChunkBytes, bytes - off));
          writer.end_message();
        }
        writer.flush();
        const auto t1 = Clock::now();
        if (k >= plan.warmup) trace_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
    }
    {
      const int fd = ::open(raw_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) throw pfc::UserError("cannot create " + raw_path);
      for (int k = 0; k < windows; ++k) {
        const auto t0 = Clock::now();
        for (int field = 0; field < 2; ++field) {
          const auto* p = reinterpret_cast<const char*>(data.data());
          for (std::size_t off = 0; off < bytes;) {
            const ssize_t w = ::write(fd, p + off, std::min(pfc::transport::kChunkBytes, bytes - off));
            if (w <= 0) throw pfc::UserError("write failed on " + raw_path);
            off += static_cast<std::size_t>(w);
          }
        }
        const auto t1 = Clock::now();
        if (k >= plan.warmup) write_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      }
      ::close(fd);
    }
    std::error_code ec;
    fs::remove(path, ec);
    fs::remove(raw_path, ec);
    std::vector<double> hash_us;
    const int inner = static_cast<int>(std::max<std::size_t>(1, (std::size_t{8} << 20) / bytes));
    for (int k = 0; k < windows + 3; ++k) {
      const auto t0 = Clock::now();
      for (int i = 0; i < inner; ++i) benchmark::DoNotOptimize(pfc::protocol::checksum(data.data(), bytes));
      const auto t1 = Clock::now();
      if (k > 0) hash_us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count() / inner);
    }
    r[n] = {stats_of(trace_us), stats_of(write_us), stats_of(hash_us)};
  }
  return r;
}

// ---------------------------------------------------------------------------
// pfc: the participants

int participant_main(const std::string& name, const std::string& transport, const std::string& case_file,
                     const Plan& plan, const std::string& out_file) {
  pfc::client::ConnectOptions options;
  options.participant = name;
  options.transport = transport;
  if (const char* e = std::getenv("PFC_ENDPOINT")) options.endpoint = e;
  options.case_file = case_file;
  options.timeout = std::chrono::milliseconds(120000);
  const bool is_a = name == "a";
  // Announce what the case file says (as pfc-dummy does): the coupler compares the
  // hello with its loaded case.
  const pfc::CaseConfig config = pfc::load_case(case_file);
  const pfc::ParticipantConfig* me = config.find_participant(name);
  if (!me) throw pfc::UserError("participant '" + name + "' is not in " + case_file);
  pfc::client::Participant p(me->role, me->offers, me->needs, options);
  pfc::client::Window w;
  if (!is_a) {  // b: send back what arrived
    while (p.next_window(w)) {
      if (p.has("x")) {
        const auto v = p.read("x");
        p.write("y", v.f64(), v.count());
      }
      p.finish_window();
    }
    return 0;
  }
  std::vector<double> x(plan.max_size());
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 + static_cast<double>(i);
  std::vector<Clock::time_point> stamps;
  stamps.reserve(plan.total() + 2);
  std::uint64_t bad = 0;
  while (p.next_window(w)) {
    stamps.push_back(Clock::now());
    const std::uint64_t k = w.index;
    if (k > 0) {  // y of window k-1 is x of window k-1 sent back
      const std::uint64_t expected = plan.size_at(k - 1);
      if (!p.has("y")) {
        ++bad;
      } else {
        const auto y = p.read("y");
        if (y.count() != expected || y.f64()[0] != static_cast<double>(k - 1)) {
          ++bad;
        } else if (k < plan.total()) {
          // Bitwise check in the second window of each segment (a warm-up window, not measured).
          for (std::size_t s = 0; s < plan.sizes.size(); ++s)
            if (k == plan.start_of(s) + 1 &&
                std::memcmp(y.f64() + 1, x.data() + 1, (expected - 1) * sizeof(double)) != 0)
              ++bad;
        }
      }
    }
    x[0] = static_cast<double>(k);
    p.write("x", x.data(), plan.size_at(k));
    p.finish_window();
  }
  write_results(out_file, segment_stats(plan, stamps));
  if (bad)
    std::fprintf(stderr, "participant a: %llu windows received a wrong y\n", static_cast<unsigned long long>(bad));
  return bad ? 3 : 0;
}

// ---------------------------------------------------------------------------
// pfc: the coupler

std::unique_ptr<pfc::trace::TraceWriter> open_trace(const pfc::CaseConfig& config) {
  if (!config.trace.enabled) return nullptr;
  pfc::trace::TraceMetadata meta;
  meta.case_name = config.name;
  meta.case_hash = config.hash;
  std::ifstream in(config.path);
  meta.case_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  for (const auto& p : config.participants) meta.participants.push_back(p.name);
  for (const auto& f : config.fields) meta.fields.push_back(f.name);
  meta.window = config.window;
  return std::make_unique<pfc::trace::TraceWriter>(config.trace.file, meta);
}

std::vector<std::string> names_of(const pfc::CaseConfig& config) {
  std::vector<std::string> names;
  for (const auto& p : config.participants) names.push_back(p.name);
  return names;
}

// Wraps the coupler's hub to tell where the coupler's time goes: waiting in
// receive(), in send(), or elsewhere (its own work: checksums, trace, bookkeeping).
class TimingHub final : public pfc::transport::HubTransport {
 public:
  explicit TimingHub(pfc::transport::HubTransport& inner) : inner_(inner), started_(Clock::now()) {}
  std::string endpoint() const override { return inner_.endpoint(); }
  void send(int participant, const pfc::protocol::Header& header, const void* payload) override {
    const auto t0 = Clock::now();
    inner_.send(participant, header, payload);
    send_ += Clock::now() - t0;
  }
  bool receive(pfc::transport::Milliseconds timeout, int& participant, pfc::transport::HubMessage& message) override {
    const auto t0 = Clock::now();
    const bool got = inner_.receive(timeout, participant, message);
    receive_ += Clock::now() - t0;
    return got;
  }
  void flush(pfc::transport::Milliseconds timeout) override { inner_.flush(timeout); }
  std::string summary() const {
    const double total = std::chrono::duration<double>(Clock::now() - started_).count();
    const double r = std::chrono::duration<double>(receive_).count(), s = std::chrono::duration<double>(send_).count();
    return fmt::format("coupler time {:.3f} s: waiting in receive {:.3f} s, in send {:.3f} s, own work {:.3f} s", total,
                       r, s, total - r - s);
  }

 private:
  pfc::transport::HubTransport& inner_;
  Clock::time_point started_;
  Clock::duration receive_{}, send_{};
};

// `serve`: the coupler as the first application of the MPMD job.
int serve_main(const std::string& case_file) {
  const pfc::CaseConfig config = pfc::load_case(case_file);
  pfc::transport::HubOptions hub_options{config.transport, names_of(config), config.directory, config.trace.enabled,
                                         case_file};
  auto hub = pfc::transport::find_transport(config.transport.type).make_hub(hub_options);
  auto trace = open_trace(config);
  TimingHub timed(*hub);
  pfc::coupler::Coupler coupler(config, timed, trace.get());
  const auto summary = coupler.run();
  std::printf("%s\n", timed.summary().c_str());
  trace.reset();
  std::printf("coupler: %llu windows in %.3f s, %.1f MB forwarded\n", static_cast<unsigned long long>(summary.windows),
              summary.wall_seconds, summary.bytes_exchanged / 1e6);
  return 0;
}

struct RunSpec {
  std::string label;     // zmq-ipc | zmq-tcp | mpi
  std::string type;      // zmq | mpi
  std::string protocol;  // ipc | tcp (zmq)
};

// Writes the case file of one run and returns its path.
std::string write_case(const RunSpec& spec, const Plan& plan, bool trace, const std::string& dir,
                       const std::string& results) {
  const std::string tag = spec.label + (trace ? "-traced" : "");
  const std::string path = dir + "/case-" + tag + ".yaml";
  const std::uint64_t windows = plan.total() + 1;  // +1: the last measured window needs the next one's start
  auto args = [&](const std::string& name) {
    std::string a = fmt::format("[participant, --name, {}, --transport, {}, --case, \"{}\"", name, spec.type, path);
    for (const auto& x : plan.args()) a += fmt::format(", \"{}\"", x);
    if (name == "a") a += fmt::format(", --out, \"{}\"", results);
    return a + "]";
  };
  std::ofstream out(path);
  out << "# generated by bench_sync_point\n"
      << "pfc_case: 1\n"
      << "name: bench_" << tag << "\n"
      << "time:\n  window: 1.0e-3\n  end: " << fmt::format("{:.17g}", static_cast<double>(windows) * 1.0e-3) << "\n"
      << "transport:\n  type: " << spec.type << "\n";
  if (spec.type == "zmq") out << "  zmq_protocol: " << spec.protocol << "\n";
  if (spec.protocol == "tcp") out << "  tcp_host: 127.0.0.1\n  tcp_port: 0\n";
  out << "  timeout: 120\n  connect_timeout: 60\n"
      << "scheme:\n  type: serial_staggered\n  order: [a, b]\n"
      << "trace:\n  enabled: " << (trace ? "true" : "false") << "\n  file: \"" << trace_dir_storage() << "/trace-"
      << tag << ".h5\"\n"
      << "participants:\n";
  for (const char* name : {"a", "b"}) {
    const bool a = name[0] == 'a';
    out << "  - name: " << name << "\n    role: " << (a ? "fluid" : "dem") << "\n    executable: \"" << self_path()
        << "\"\n    args: " << args(name) << "\n    dt: 1.0e-3\n    offers: [" << (a ? "x" : "y") << "]\n    needs: ["
        << (a ? "y" : "x") << "]\n";
  }
  if (!out) throw pfc::UserError("cannot write " + path);
  return path;
}

// One coupled run; returns a's per-window round trips by array size.
Results run_pfc(const RunSpec& spec, const Plan& plan, bool trace, const std::string& dir) {
  const std::string tag = spec.label + (trace ? "-traced" : "");
  const std::string results = dir + "/pfc-" + tag + ".txt";
  std::error_code ec;
  fs::remove(results, ec);
  const std::string case_file = write_case(spec, plan, trace, dir, results);
  const pfc::CaseConfig config = pfc::load_case(case_file);

  if (spec.type == "mpi") {
    auto cmd = mpirun_prefix();
    for (const auto& a : {"-np", "1"}) cmd.push_back(a);
    for (const auto& a : {self_path(), std::string("serve"), std::string("--case"), case_file}) cmd.push_back(a);
    for (const auto& p : config.participants) {
      for (const auto& a : {":", "-np", "1"}) cmd.push_back(a);
      cmd.push_back(p.executable);
      cmd.insert(cmd.end(), p.args.begin(), p.args.end());
    }
    run_checked(cmd, dir + "/mpi-" + tag + ".log", "the MPI run (" + tag + ")");
  } else {
    // As `pfc run` does for zmq: the coupler here, the participants as children.
    pfc::transport::keep_received_frame_memory(pfc::transport::FrameMemory::coupler);
    pfc::transport::HubOptions hub_options{config.transport, names_of(config), dir, config.trace.enabled, config.path};
    auto hub = pfc::transport::find_transport(config.transport.type).make_hub(hub_options);
    auto tracer = open_trace(config);
    pfc::transport::ChildProcesses children;
    for (const auto& p : config.participants)
      children.start(p,
                     {{"PFC_PARTICIPANT", p.name},
                      {"PFC_TRANSPORT", spec.type},
                      {"PFC_ENDPOINT", hub->endpoint()},
                      {"PFC_CASE", config.path},
                      {"PFC_TIMEOUT", "120"}},
                     dir + "/" + tag + "-" + p.name + ".log");
    TimingHub timed(*hub);
    pfc::coupler::Coupler coupler(config, timed, tracer.get(), [&](int i) { return children.ended(i); });
    coupler.run();
    if (std::getenv("PFC_BENCH_HUB_TIMING")) std::fprintf(stderr, "  %s: %s\n", tag.c_str(), timed.summary().c_str());
    children.stop_all(20.0);
    tracer.reset();
    for (std::size_t i = 0; i < config.participants.size(); ++i)
      if (children.exit_code(static_cast<int>(i)) != 0)
        throw pfc::UserError(fmt::format("participant {} of {} exited with {}:\n{}", config.participants[i].name, tag,
                                         children.exit_code(static_cast<int>(i)),
                                         children.log_tail(static_cast<int>(i), 10)));
  }
  fs::remove(config.trace.file, ec);  // up to a few GB with large arrays
  return read_results(results);
}

// ---------------------------------------------------------------------------
// The report

double gbps(std::uint64_t doubles, double us, int directions) {
  return us > 0 ? directions * static_cast<double>(doubles * sizeof(double)) / (us * 1e-6) / 1e9 : 0;
}

std::string doubles_text(std::uint64_t n) {
  int e = 0;
  std::uint64_t m = n;
  while (m >= 10 && m % 10 == 0) {
    m /= 10;
    ++e;
  }
  return m == 1 ? fmt::format("1e{}", e) : std::to_string(n);
}

std::string mark(bool pass) { return pass ? "PASS" : "MISS"; }

struct Row {
  std::string transport;
  std::uint64_t n;
  Stats raw, pfc, traced, copy;                               // raw, pfc, traced: the round with the lowest median
  std::vector<double> raw_rounds, pfc_rounds, traced_rounds;  // median of each round [us]
};

std::string machine_text() {
  std::ifstream in("/proc/cpuinfo");
  std::string line, model = "?";
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  return fmt::format("{}, {} cores", model, std::thread::hardware_concurrency());
}

void print_report(const std::vector<Row>& rows, const std::map<std::uint64_t, TraceFigures>& trace_alone, bool quick,
                  bool tuned, double seconds) {
  std::printf("\n## pfc sync point vs raw transport (%s run%s, %.0f s)\n\n", quick ? "quick" : "full",
              tuned ? ", --tune-malloc" : "", seconds);
  if (!rows.empty() && rows.front().pfc_rounds.size() > 1)
    std::printf("Each figure is the best of %zu rounds (lowest median of the round's round trips).\n",
                rows.front().pfc_rounds.size());
  std::printf("Traces written to %s.\n", trace_dir_storage().c_str());
  std::printf("Machine: %s. Round trips are medians; bandwidth = 2 x array bytes / round trip\n",
              machine_text().c_str());
  std::printf("(bytes delivered per second, both directions); memcpy = array bytes / time of one copy.\n\n");
  std::printf(
      "| transport | doubles | raw RT [us] | pfc RT [us] | pfc/raw | raw BW [GB/s] | pfc BW [GB/s] | pfc/raw BW "
      "| traced RT [us] | traced/untraced | memcpy [GB/s] |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Row& r : rows) {
    const double ratio = r.pfc.median_us / r.raw.median_us;
    const double raw_bw = gbps(r.n, r.raw.median_us, 2), pfc_bw = gbps(r.n, r.pfc.median_us, 2);
    const double bw_ratio = pfc_bw / raw_bw;
    const double trace_ratio = r.traced.median_us / r.pfc.median_us;
    const std::string ratio_text =
        fmt::format("{:.2f}{}", ratio, r.n == 1000 ? (ratio <= 2.0 ? " PASS" : " MISS") : "");
    const std::string bw_text =
        fmt::format("{:.2f}{}", bw_ratio, r.n == 10000000 ? (bw_ratio >= 0.8 ? " PASS" : " MISS") : "");
    std::printf("| %s | %s | %.1f | %.1f | %s | %.3f | %.3f | %s | %.1f | %.2f %s | %.2f |\n", r.transport.c_str(),
                doubles_text(r.n).c_str(), r.raw.median_us, r.pfc.median_us, ratio_text.c_str(), raw_bw, pfc_bw,
                bw_text.c_str(), r.traced.median_us, trace_ratio, mark(trace_ratio <= 2.0).c_str(),
                gbps(r.n, r.copy.median_us, 1));
  }
  std::printf("\nTargets:\n");
  std::vector<std::string> transports;
  for (const Row& r : rows)
    if (std::find(transports.begin(), transports.end(), r.transport) == transports.end())
      transports.push_back(r.transport);
  for (const auto& t : transports) {
    std::string small = "not measured", large = "not measured", traced;
    bool trace_ok = true;
    for (const Row& r : rows) {
      if (r.transport != t) continue;
      const double ratio = r.pfc.median_us / r.raw.median_us;
      const double bw_ratio = r.raw.median_us / r.pfc.median_us;
      const double trace_ratio = r.traced.median_us / r.pfc.median_us;
      if (r.n == 1000) small = fmt::format("{} ({:.2f}x raw)", mark(ratio <= 2.0), ratio);
      if (r.n == 10000000) large = fmt::format("{} ({:.0f}% of raw)", mark(bw_ratio >= 0.8), 100 * bw_ratio);
      if (trace_ratio > 2.0) {
        trace_ok = false;
        traced += fmt::format(" {}: {:.2f}x", doubles_text(r.n), trace_ratio);
      }
    }
    std::printf("  %-8s pfc RT <= 2x raw at 1e3: %s; pfc BW >= 80%% of raw at 1e7: %s; tracing <= 2x: %s%s\n",
                t.c_str(), small.c_str(), large.c_str(), mark(trace_ok).c_str(), traced.c_str());
  }
  // The same ratios paired within each round (the parts of one round run one
  // right after the other), and their median: the load of this shared machine
  // drifts over a run, and a best-of-rounds ratio can pair a quiet round of
  // one part with a loaded round of the other.
  if (!rows.empty() && rows.front().pfc_rounds.size() > 1) {
    std::printf("\nPaired within each round (median of the per-round ratios, then each round's):\n");
    auto paired = [](const std::vector<double>& num, const std::vector<double>& den, bool inverse) {
      std::vector<double> q;
      for (std::size_t i = 0; i < std::min(num.size(), den.size()); ++i)
        q.push_back(inverse ? den[i] / num[i] : num[i] / den[i]);
      if (q.empty()) return std::pair<double, std::string>{0.0, "-"};
      std::string text;
      for (double x : q) text += fmt::format(" {:.2f}", x);
      std::vector<double> sorted = q;
      std::sort(sorted.begin(), sorted.end());
      const std::size_t m = sorted.size();
      const double median = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
      return std::pair<double, std::string>{median, text};
    };
    for (const Row& r : rows) {
      const auto rt = paired(r.pfc_rounds, r.raw_rounds, false);
      const auto bw = paired(r.pfc_rounds, r.raw_rounds, true);
      const auto tr = paired(r.traced_rounds, r.pfc_rounds, false);
      std::string marks;
      if (r.n == 1000 && !r.raw_rounds.empty()) marks += fmt::format(" RT {}", mark(rt.first <= 2.0));
      if (r.n == 10000000 && !r.raw_rounds.empty()) marks += fmt::format(" BW {}", mark(bw.first >= 0.8));
      if (!r.traced_rounds.empty()) marks += fmt::format(" tracing {}", mark(tr.first <= 2.0));
      std::printf("  %-8s %4s  pfc/raw %.2f [%s ]  pfc/raw BW %.2f [%s ]  traced/untraced %.2f [%s ]%s\n",
                  r.transport.c_str(), doubles_text(r.n).c_str(), rt.first, rt.second.c_str(), bw.first,
                  bw.second.c_str(), tr.first, tr.second.c_str(), marks.c_str());
    }
  }
  std::printf("\nSpread: the median of each round [us] (the table shows the lowest), and min / mean of that round:\n");
  auto rounds_text = [](const std::vector<double>& v) {
    std::string t;
    for (double x : v) t += fmt::format("{}{:.1f}", t.empty() ? "" : " ", x);
    return t.empty() ? std::string("-") : t;
  };
  for (const Row& r : rows)
    std::printf("  %-8s %4s  raw [%s] %.1f/%.1f  pfc [%s] %.1f/%.1f  traced [%s] %.1f/%.1f\n", r.transport.c_str(),
                doubles_text(r.n).c_str(), rounds_text(r.raw_rounds).c_str(), r.raw.min_us, r.raw.mean_us,
                rounds_text(r.pfc_rounds).c_str(), r.pfc.min_us, r.pfc.mean_us, rounds_text(r.traced_rounds).c_str(),
                r.traced.min_us, r.traced.mean_us);
  if (trace_alone.empty()) return;
  std::printf(
      "\nPieces, in this process: XXH3 payload checksum of one array; the trace writer alone (one window = x "
      "and y\nin 1 MiB pieces + flush(), as the coupler records them); write(2) of the same bytes to the same "
      "folder:\n\n");
  std::printf(
      "| doubles | XXH3 [us] | XXH3 [GB/s] | trace window [us] | trace [GB/s] | write(2) [us] | write(2) [GB/s] |\n"
      "|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const auto& [n, f] : trace_alone)
    std::printf("| %s | %.1f | %.2f | %.1f | %.3f | %.1f | %.3f |\n", doubles_text(n).c_str(), f.checksum.median_us,
                gbps(n, f.checksum.median_us, 1), f.trace.median_us, gbps(n, f.trace.median_us, 2), f.write.median_us,
                gbps(n, f.write.median_us, 2));
  // A window's trace is written no faster than by the writer alone, so in a
  // steady run traced/untraced >= (trace window) / (untraced RT), whatever the
  // transport does. Where this floor exceeds 2 the target is out of reach on
  // this machine: the exchange moves bytes faster than the page cache takes
  // them. Only from 1e6 doubles: the writer-alone window includes a flush(),
  // which the recorder skips while later windows queue up, so for small
  // windows it overstates the writer's share.
  std::printf(
      "\nTracing floor from 1e6 doubles: the trace writer alone per window / the untraced pfc round trip "
      "(traced/untraced can be no lower):\n");
  for (const Row& r : rows) {
    const auto f = trace_alone.find(r.n);
    if (r.n < 1000000 || f == trace_alone.end() || r.traced_rounds.empty() || r.pfc.median_us <= 0) continue;
    const double floor = f->second.trace.median_us / r.pfc.median_us;
    std::printf("  %-8s %4s  floor %.2f%s\n", r.transport.c_str(), doubles_text(r.n).c_str(), floor,
                floor > 2.0 ? "  (> 2: tracing <= 2x is out of reach on this machine)" : "");
  }
}

struct DriverOptions {
  bool quick = false, tuned = false, keep = false, trace_probe = true;
  std::vector<std::string> transports{"zmq-ipc", "zmq-tcp", "mpi"};
  std::vector<std::string> parts{"raw", "pfc", "traced"};
  std::vector<std::uint64_t> sizes;  // override of the plan
  std::vector<int> windows;
  int rounds = 0;         // 0: 3, or 1 with --quick
  std::string trace_dir;  // "" = the work folder in /tmp
};

int driver_main(const DriverOptions& o) {
  const bool quick = o.quick;
  Plan plan;
  plan.sizes = {1000, 10000, 100000, 1000000, 10000000};
  // Round trips per size and round (the first 2 of each are not measured).
  // 1e7 doubles get 14 measured: the median of fewer swung by 20 % between
  // rounds on a shared 2-core machine.
  plan.windows = quick ? std::vector<int>{300, 200, 60, 12, 5} : std::vector<int>{1000, 600, 200, 40, 16};
  plan.warmup = 2;
  const int rounds_count = o.rounds > 0 ? o.rounds : quick ? 1 : 3;
  if (!o.sizes.empty()) {
    plan.sizes = o.sizes;
    plan.windows = o.windows;
    if (plan.windows.size() != plan.sizes.size()) throw pfc::UserError("--windows needs one count per --sizes entry");
    for (int w : plan.windows)
      if (w < plan.warmup + 1) throw pfc::UserError(fmt::format("--windows: at least {} per size", plan.warmup + 1));
  }
  auto wanted = [&](const char* part) { return std::find(o.parts.begin(), o.parts.end(), part) != o.parts.end(); };

  char dir_template[] = "/tmp/pfc-bench-XXXXXX";  // short: ipc paths are limited to ~100 characters
  const char* made = ::mkdtemp(dir_template);
  if (!made) throw pfc::UserError("cannot create a folder in /tmp");
  const std::string dir = made;
  const auto started = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - started).count(); };

  std::fprintf(stderr, "bench_sync_point: work folder %s\n", dir.c_str());
  {
    const std::string copy = dir + "/bench_sync_point";
    fs::copy_file("/proc/self/exe", copy);
    fs::permissions(copy, fs::perms::owner_all);
    self_path_storage() = copy;
  }
  if (o.trace_dir.empty()) {
    trace_dir_storage() = dir;
  } else {
    std::string t = o.trace_dir + "/pfc-bench-traces-XXXXXX";
    if (!::mkdtemp(t.data()))
      throw pfc::UserError(fmt::format("--trace-dir: cannot create a folder in {}", o.trace_dir));
    trace_dir_storage() = t;
  }
  struct Cleanup {
    std::string dir, traces;
    bool keep;
    bool ok = false;
    ~Cleanup() {
      std::error_code ec;
      if (traces != dir) fs::remove_all(traces, ec);
      if (keep || !ok) {
        std::fprintf(stderr, "bench_sync_point: case files and logs are in %s\n", dir.c_str());
        return;
      }
      fs::remove_all(dir, ec);
    }
  } cleanup{dir, trace_dir_storage(), o.keep};
  const Results copy = memcpy_figures(plan, quick ? 5 : 15);
  // Rounds spread each measurement over the run, so a burst of load from other
  // programs spoils one round of it, not the figure: the table takes the round
  // with the lowest median.
  std::vector<RunSpec> specs;
  for (const auto& label : o.transports) {
    if (label == "zmq-ipc")
      specs.push_back({label, "zmq", "ipc"});
    else if (label == "zmq-tcp")
      specs.push_back({label, "zmq", "tcp"});
    else if (label == "mpi")
      specs.push_back({label, "mpi", ""});
    else
      throw pfc::UserError("unknown transport '" + label + "'; expected zmq-ipc, zmq-tcp or mpi");
  }
  std::vector<Row> rows;
  for (const auto& spec : specs)
    for (const std::uint64_t n : plan.sizes) rows.push_back({spec.label, n, {}, {}, {}, copy.at(n), {}, {}, {}});
  auto keep_best = [](Stats& best, std::vector<double>& rounds, const Stats& s) {
    rounds.push_back(s.median_us);
    if (best.n == 0 || s.median_us < best.median_us) best = s;
  };
  for (int round = 0; round < rounds_count; ++round) {
    for (const auto& spec : specs) {
      const std::string label = fmt::format("{} (round {}/{})", spec.label, round + 1, rounds_count);
      Results raw, pfc, traced;
      std::fprintf(stderr, "[%6.1f s] %s: raw ping-pong\n", elapsed(), label.c_str());
      if (wanted("raw")) raw = spec.type == "mpi" ? raw_mpi(plan, dir) : raw_zmq(plan, spec.protocol, dir);
      std::fprintf(stderr, "[%6.1f s] %s: pfc, trace off\n", elapsed(), label.c_str());
      if (wanted("pfc")) pfc = run_pfc(spec, plan, false, dir);
      std::fprintf(stderr, "[%6.1f s] %s: pfc, trace on\n", elapsed(), label.c_str());
      if (wanted("traced")) traced = run_pfc(spec, plan, true, dir);
      for (Row& r : rows) {
        if (r.transport != spec.label) continue;
        if (wanted("raw")) keep_best(r.raw, r.raw_rounds, raw.at(r.n));
        if (wanted("pfc")) keep_best(r.pfc, r.pfc_rounds, pfc.at(r.n));
        if (wanted("traced")) keep_best(r.traced, r.traced_rounds, traced.at(r.n));
      }
    }
  }
  std::map<std::uint64_t, TraceFigures> trace_alone;
  if (o.trace_probe) {
    std::fprintf(stderr, "[%6.1f s] trace writer alone\n", elapsed());
    trace_alone = trace_writer_figures(plan, trace_dir_storage());
  }
  std::fprintf(stderr, "[%6.1f s] done\n", elapsed());
  print_report(rows, trace_alone, quick, o.tuned, elapsed());
  cleanup.ok = true;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"bench_sync_point: cost of one pfc sync point next to the bare transport and memcpy"};
  DriverOptions o;
  app.add_flag("--quick", o.quick, "sub-minute run: fewer repetitions");
  app.add_option("--transports", o.transports, "which of zmq-ipc, zmq-tcp, mpi (default: all)")->delimiter(',');
  app.add_option("--parts", o.parts, "which of raw, pfc, traced (default: all)")->delimiter(',');
  app.add_option("--sizes", o.sizes, "array sizes [doubles] instead of 1e3..1e7")->delimiter(',');
  app.add_option("--windows", o.windows, "round trips per size (with --sizes), the first 2 not measured")
      ->delimiter(',');
  app.add_option("--rounds", o.rounds,
                 "repeat every measurement this often, report the best round (default 3, --quick 1)");
  app.add_flag("--keep", o.keep, "keep the work folder in /tmp (case files, logs)");
  app.add_option("--trace-dir", o.trace_dir, "write the traces in this folder (e.g. /dev/shm: without the disk's cost)")
      ->check(CLI::ExistingDirectory);
  app.add_flag("!--no-trace-probe", o.trace_probe, "skip the trace-writer-alone figures");
  bool& tune_malloc = o.tuned;
  app.add_flag("--tune-malloc", tune_malloc,
               "run every process with MALLOC_MMAP_THRESHOLD_=32 MiB, MALLOC_TRIM_THRESHOLD_=256 MiB and "
               "MALLOC_ARENA_MAX=1 (glibc stops returning and re-faulting the memory of each 1 MiB frame)");

  // Hidden modes: the other processes of a measurement.
  Plan plan;
  std::string name, transport = "zmq", case_file, out, endpoint;
  auto* participant = app.add_subcommand("participant", "")->group("");
  participant->add_option("--name", name)->required();
  participant->add_option("--transport", transport);
  participant->add_option("--case", case_file);
  participant->add_option("--out", out);
  plan.add_options(participant);
  auto* serve = app.add_subcommand("serve", "")->group("");
  serve->add_option("--case", case_file)->required();
  Plan raw_plan;
  auto* echo = app.add_subcommand("raw-zmq-echo", "")->group("");
  echo->add_option("--endpoint", endpoint)->required();
  raw_plan.add_options(echo);
  auto* raw = app.add_subcommand("raw-mpi", "")->group("");
  raw_plan.add_options(raw);
  raw->add_option("--out", out)->required();
  CLI11_PARSE(app, argc, argv);

  try {
    if (*participant) return participant_main(name, transport, case_file, plan, out);
    if (*serve) return serve_main(case_file);
    if (*echo) return raw_zmq_echo_main(endpoint, raw_plan);
    if (*raw) return raw_mpi_main(raw_plan, out);
    if (tune_malloc && !std::getenv("MALLOC_TRIM_THRESHOLD_")) {
      // glibc reads these at start-up: start again with them, for this process and every child.
      ::setenv("MALLOC_MMAP_THRESHOLD_", "33554432", 1);
      ::setenv("MALLOC_TRIM_THRESHOLD_", "268435456", 1);
      ::setenv("MALLOC_ARENA_MAX", "1", 1);  // ZeroMQ's I/O thread allocates received frames in its own arena otherwise
      const std::string self = self_path();
      ::execv(self.c_str(), argv);
      throw pfc::UserError("cannot restart with the tuned malloc settings");
    }
    return driver_main(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_sync_point: %s\n", e.what());
    return 1;
  }
}
