// The HDF5 trace: what TraceWriter records, TraceReader gives back bit for bit,
// also after the writer was killed (kill -9) between two flushes.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/header.hpp"
#include "pfc/trace/trace_reader.hpp"
#include "pfc/trace/trace_writer.hpp"

namespace {

namespace fs = std::filesystem;
using pfc::UserError;
using pfc::protocol::ElementType;
using pfc::protocol::Header;
using pfc::protocol::MessageKind;
using pfc::trace::TraceMetadata;
using pfc::trace::TraceReader;
using pfc::trace::TraceWriter;

// A fresh directory per test, removed afterwards.
class TraceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           (std::string("pfc-trace-") + info->test_suite_name() + "-" + info->name() + "-" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  fs::path dir_;
};

TraceMetadata sample_metadata() {
  TraceMetadata m;
  m.case_name = "fluidised-bed";
  m.case_hash = "0123456789abcdef";
  m.case_text = "case: fluidised-bed\nwindow: 1e-3\n";
  m.participants = {"fluid", "dem"};
  m.fields = {"velocity", "drag", "porosity"};
  m.window = 1e-3;
  return m;
}

std::vector<std::byte> random_bytes(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<std::byte> bytes(n);
  for (std::size_t i = 0; i < n; i += 8) {
    const std::uint64_t v = rng();
    std::memcpy(bytes.data() + i, &v, std::min<std::size_t>(8, n - i));
  }
  return bytes;
}

// A message as the codec would deliver it: consistent shape, payload checksum
// and header checksum (via a wire round trip).
struct Msg {
  Header header;
  std::vector<std::byte> payload;
};
Msg make_message(MessageKind kind, ElementType type, std::vector<std::uint64_t> shape, std::uint64_t seed,
                 std::uint64_t sync_point = pfc::protocol::kNoSyncPoint,
                 std::uint32_t field = pfc::protocol::kNoField) {
  Msg m;
  Header& h = m.header;
  h.kind = kind;
  h.sender = static_cast<std::uint16_t>(seed % 2);
  h.receiver = pfc::protocol::kCoupler;
  h.field = field;
  h.sync_point = sync_point;
  h.time = sync_point == pfc::protocol::kNoSyncPoint ? 0.0 : 1e-3 * static_cast<double>(sync_point);
  std::uint64_t bytes = pfc::protocol::element_size(type);
  for (std::uint64_t e : shape) bytes *= e;
  m.payload = random_bytes(type == ElementType::none ? 0 : bytes, seed);
  pfc::protocol::describe_payload(h, type, shape, m.payload.data());
  std::array<std::byte, pfc::protocol::kHeaderSize> wire{};
  pfc::protocol::encode_header(h, wire.data());
  h = pfc::protocol::decode_header(wire.data(), wire.size());
  return m;
}

// Headers are equal when their wire forms are (that covers every field but the
// header checksum, which the encoder recomputes) and their checksums are.
void expect_same_header(const Header& a, const Header& b, std::size_t i) {
  std::array<std::byte, pfc::protocol::kHeaderSize> wa{}, wb{};
  pfc::protocol::encode_header(a, wa.data());
  pfc::protocol::encode_header(b, wb.data());
  EXPECT_EQ(wa, wb) << "header of message " << i;
  EXPECT_EQ(a.header_checksum, b.header_checksum) << "header checksum of message " << i;
}

void expect_trace_holds(const TraceReader& reader, const std::vector<Msg>& expected) {
  ASSERT_EQ(reader.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    expect_same_header(reader.header(i), expected[i].header, i);
    EXPECT_TRUE(reader.payload(i) == expected[i].payload) << "payload of message " << i;
  }
}

std::string error_of(const std::string& path) {
  try {
    TraceReader reader(path);
  } catch (const UserError& e) {
    return e.what();
  }
  return "no error";
}

using TraceRoundTrip = TraceTest;

TEST_F(TraceRoundTrip, HeadersAndPayloadsOfSeveralKindsAndSizes) {
  const std::string file = path("trace.h5");
  std::vector<Msg> sent = {
      make_message(MessageKind::hello, ElementType::u8, {37}, 1),
      make_message(MessageKind::welcome, ElementType::u8, {120}, 2),
      make_message(MessageKind::advance, ElementType::none, {}, 3, 0),
      make_message(MessageKind::data, ElementType::u8, {1}, 4, 0, 1),            // 1 byte
      make_message(MessageKind::data, ElementType::f64, {100000}, 5, 0, 0),      // 1e5 doubles
      make_message(MessageKind::data, ElementType::f32, {0}, 6, 0, 2),           // 0 elements
      make_message(MessageKind::data, ElementType::i32, {3, 5, 7, 2}, 7, 0, 2),  // rank 4
      make_message(MessageKind::ack, ElementType::none, {}, 8, 0),
      make_message(MessageKind::heartbeat, ElementType::none, {}, 9),
      make_message(MessageKind::data, ElementType::i64, {2, 50000}, 10, 1, 1),
      make_message(MessageKind::error, ElementType::u8, {11}, 11, 1),
      make_message(MessageKind::bye, ElementType::none, {}, 12),
  };
  std::uint64_t bytes = 0;
  {
    TraceWriter writer(file, sample_metadata());
    for (std::size_t i = 0; i < sent.size(); ++i) {
      writer.record(sent[i].header, sent[i].payload.data());
      bytes += sent[i].payload.size();
      if (i % 4 == 3) writer.flush();
    }
    EXPECT_EQ(writer.messages(), sent.size());
    EXPECT_EQ(writer.payload_bytes(), bytes);
  }
  TraceReader reader(file);
  expect_trace_holds(reader, sent);
  EXPECT_EQ(reader.header(2).kind, MessageKind::advance);
  EXPECT_EQ(reader.header(4).payload_bytes, 800000u);
}

// Pieces below, at and above the size that bypasses the staging buffer, and
// enough small messages to overflow it, in one file: offsets must stay right.
TEST_F(TraceRoundTrip, PayloadInPiecesAndManySmallMessages) {
  const std::string file = path("pieces.h5");
  std::vector<Msg> sent;
  sent.push_back(make_message(MessageKind::data, ElementType::u8, {3'000'007}, 20, 0, 0));
  for (int i = 0; i < 3000; ++i)
    sent.push_back(make_message(MessageKind::data, ElementType::f64, {251}, 100 + i, 0, 1));
  sent.push_back(make_message(MessageKind::data, ElementType::u8, {(1u << 18) + 5}, 21, 0, 2));
  {
    TraceWriter writer(file, sample_metadata());
    // The large message in pieces: tiny, exactly 256 KiB, large, odd remainder.
    const std::size_t pieces[] = {1, 262144, 2'000'000, 3};
    const std::byte* p = sent[0].payload.data();
    std::size_t left = sent[0].payload.size();
    writer.begin_message(sent[0].header);
    for (std::size_t piece : pieces) {
      writer.append_payload(p, piece);
      p += piece;
      left -= piece;
    }
    writer.append_payload(p, left);
    writer.end_message();
    for (std::size_t i = 1; i < sent.size(); ++i) {
      writer.record(sent[i].header, sent[i].payload.data());
      if (i % 1000 == 0) writer.flush();
    }
  }
  expect_trace_holds(TraceReader(file), sent);
}

// More messages in one window than the writer keeps in memory between flushes.
TEST_F(TraceRoundTrip, ManyMessagesWithoutFlush) {
  const std::string file = path("many.h5");
  const std::size_t n = 70000;
  {
    TraceWriter writer(file, sample_metadata());
    for (std::size_t i = 0; i < n; ++i) {
      Header h;
      h.kind = MessageKind::heartbeat;
      h.sync_point = i;
      writer.record(h, nullptr);
    }
  }
  TraceReader reader(file);
  ASSERT_EQ(reader.size(), n);
  EXPECT_EQ(reader.header(n - 1).sync_point, n - 1);
  EXPECT_EQ(reader.header(n - 1).kind, MessageKind::heartbeat);
}

using TraceMetadataRoundTrip = TraceTest;

TEST_F(TraceMetadataRoundTrip, AllFieldsComeBack) {
  const std::string file = path("meta.h5");
  TraceMetadata m = sample_metadata();
  m.case_name = "Wirbelschicht \xc3\xa4\xc3\xb6\xc3\xbc";  // UTF-8 survives
  m.participants = {"fluid", "dem", "rigid body"};
  m.window = 2.5e-4;
  m.case_text.clear();
  for (int i = 0; i < 20000; ++i) m.case_text += "line " + std::to_string(i) + "\n";  // ~200 kB
  { TraceWriter writer(file, m); }
  TraceReader reader(file);
  const TraceMetadata& r = reader.metadata();
  EXPECT_EQ(r.case_name, m.case_name);
  EXPECT_EQ(r.case_hash, m.case_hash);
  EXPECT_EQ(r.case_text, m.case_text);
  EXPECT_EQ(r.participants, m.participants);
  EXPECT_EQ(r.fields, m.fields);
  EXPECT_EQ(r.window, m.window);
  EXPECT_EQ(reader.size(), 0u);
}

TEST_F(TraceMetadataRoundTrip, EmptyListsAndStrings) {
  const std::string file = path("empty.h5");
  { TraceWriter writer(file, TraceMetadata{}); }
  TraceReader reader(file);
  EXPECT_EQ(reader.metadata().case_name, "");
  EXPECT_EQ(reader.metadata().case_text, "");
  EXPECT_TRUE(reader.metadata().participants.empty());
  EXPECT_TRUE(reader.metadata().fields.empty());
  EXPECT_EQ(reader.metadata().window, 0.0);
}

using TraceErrors = TraceTest;

TEST_F(TraceErrors, NonExistentPath) {
  const std::string file = path("no-such-trace.h5");
  const std::string what = error_of(file);
  EXPECT_NE(what.find(file), std::string::npos) << what;
  EXPECT_NE(what.find("does not exist"), std::string::npos) << what;
}

TEST_F(TraceErrors, TextFileIsNotATrace) {
  const std::string file = path("notes.txt");
  std::ofstream(file) << "this is not HDF5\n";
  const std::string what = error_of(file);
  EXPECT_NE(what.find(file), std::string::npos) << what;
  EXPECT_NE(what.find("not a pfc trace"), std::string::npos) << what;
}

TEST_F(TraceErrors, OtherHdf5FileIsNotATrace) {
  const std::string file = path("other.h5");
  H5Fclose(H5Fcreate(file.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const std::string what = error_of(file);
  EXPECT_NE(what.find(file), std::string::npos) << what;
  EXPECT_NE(what.find("not a pfc trace"), std::string::npos) << what;
}

TEST_F(TraceErrors, MissingDataset) {
  const std::string file = path("cut.h5");
  { TraceWriter writer(file, sample_metadata()); }
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Ldelete(f, "/messages", H5P_DEFAULT), 0);
  H5Fclose(f);
  const std::string what = error_of(file);
  EXPECT_NE(what.find(file), std::string::npos) << what;
  EXPECT_NE(what.find("/messages"), std::string::npos) << what;
}

TEST_F(TraceErrors, NewerFormatVersion) {
  const std::string file = path("future.h5");
  { TraceWriter writer(file, sample_metadata()); }
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  ASSERT_GE(H5Adelete(f, "format"), 0);
  const hid_t type = H5Tcopy(H5T_C_S1);
  H5Tset_size(type, H5T_VARIABLE);
  const hid_t space = H5Screate(H5S_SCALAR);
  const hid_t attr = H5Acreate2(f, "format", type, space, H5P_DEFAULT, H5P_DEFAULT);
  const char* value = "pfc-trace 2";
  ASSERT_GE(H5Awrite(attr, type, &value), 0);
  H5Aclose(attr);
  H5Sclose(space);
  H5Tclose(type);
  H5Fclose(f);
  const std::string what = error_of(file);
  EXPECT_NE(what.find("pfc-trace 2"), std::string::npos) << what;
}

TEST_F(TraceErrors, CannotCreateFile) {
  const std::string file = path("missing-dir/trace.h5");
  try {
    TraceWriter writer(file, sample_metadata());
    FAIL() << "no error";
  } catch (const UserError& e) {
    EXPECT_NE(std::string(e.what()).find(file), std::string::npos) << e.what();
  }
}

using TraceSummary = TraceTest;

TEST_F(TraceSummary, NamesFieldsKindsAndSyncPoints) {
  const std::string file = path("summary.h5");
  {
    TraceWriter writer(file, sample_metadata());
    for (std::uint64_t w = 3; w < 6; ++w) {
      Msg a = make_message(MessageKind::advance, ElementType::none, {}, w, w);
      Msg v = make_message(MessageKind::data, ElementType::f64, {1000}, w, w, 0);
      Msg d = make_message(MessageKind::data, ElementType::f64, {10}, w, w, 1);
      for (const Msg* m : {&a, &v, &d}) writer.record(m->header, m->payload.data());
      writer.flush();
    }
  }
  const std::string s = TraceReader(file).summary();
  for (const char* expected : {"fluidised-bed", "0123456789abcdef", "fluid", "dem", "velocity", "drag", "porosity",
                               "advance", "data", "3 .. 5", "24.0 kB"})
    EXPECT_NE(s.find(expected), std::string::npos) << "'" << expected << "' missing in:\n" << s;
}

// Gtest runs suites named ...DeathTest first, before any other test forks.
using TraceInvariantsDeathTest = TraceTest;

TEST_F(TraceInvariantsDeathTest, PayloadShorterThanTheHeaderSaysIsABug) {
  const std::string file = path("short.h5");
  const Msg m = make_message(MessageKind::data, ElementType::f64, {10}, 1, 0, 0);
  EXPECT_DEATH(
      {
        TraceWriter writer(file, sample_metadata());
        writer.begin_message(m.header);
        writer.append_payload(m.payload.data(), 79);
        writer.end_message();
      },
      "ended after 79 payload bytes, its header says 80");
}

// --- Crash safety -----------------------------------------------------------

// The windows a writer records in the crash tests: an array large enough to
// be written straight to the file (320 kB), a small one (staged) and an empty
// message.
std::vector<Msg> window_messages(std::uint64_t w) {
  return {make_message(MessageKind::data, ElementType::f64, {40000}, 3 * w, w, 0),
          make_message(MessageKind::data, ElementType::f32, {17}, 3 * w + 1, w, 1),
          make_message(MessageKind::ack, ElementType::none, {}, 3 * w + 2, w)};
}

// A forked writer process. It can tell the parent "ready" once; it is killed
// and reaped at the latest when the Child goes out of scope, so a failing
// check in the parent never leaves it running (holding the test's stdout).
class Child {
 public:
  // Runs body(child) in the child process, which then waits to be killed.
  template <typename Body>
  explicit Child(Body body) {
    if (pipe(ready_) != 0) return;
    pid_ = fork();
    if (pid_ == 0) {
      close(ready_[0]);
      try {
        body(*this);
      } catch (...) {
        _exit(2);
      }
      pause();
      _exit(3);
    }
    close(ready_[1]);
  }
  ~Child() {
    if (pid_ > 0 && !reaped_) kill_and_wait();
    if (pid_ != 0) close(ready_[0]);
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  bool started() const { return pid_ > 0; }
  void signal_ready() {  // in the child
    if (write(ready_[1], "r", 1) != 1) _exit(2);
  }
  bool wait_ready() {  // in the parent; false when the child died first
    char c;
    return read(ready_[0], &c, 1) == 1;
  }
  // Returns the wait status; `send` = 0 only waits (the child kills itself).
  int kill_and_wait(int send = SIGKILL) {
    if (send) kill(pid_, send);
    int status = 0;
    waitpid(pid_, &status, 0);
    reaped_ = true;
    return status;
  }

 private:
  pid_t pid_ = -1;
  int ready_[2] = {-1, -1};
  bool reaped_ = false;
};

bool killed_by_sigkill(int status) { return WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL; }

using TraceCrash = TraceTest;

TEST_F(TraceCrash, KillAfterFlushLeavesExactlyTheFlushedMessages) {
  const std::string file = path("crash.h5");
  const std::uint64_t flushed_windows = 4;
  Child child([&](Child&) {
    TraceWriter writer(file, sample_metadata());
    for (std::uint64_t w = 0; w < flushed_windows; ++w) {
      for (const Msg& m : window_messages(w)) writer.record(m.header, m.payload.data());
      writer.flush();
    }
    // Recorded but never flushed: must not show up, and must not spoil the rest.
    for (std::uint64_t w = flushed_windows; w < flushed_windows + 2; ++w)
      for (const Msg& m : window_messages(w)) writer.record(m.header, m.payload.data());
    Msg big = make_message(MessageKind::data, ElementType::u8, {5'000'000}, 99, 9, 2);
    writer.begin_message(big.header);
    writer.append_payload(big.payload.data(), 3'000'000);  // dies in the middle of a message
    kill(getpid(), SIGKILL);
  });
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(killed_by_sigkill(child.kill_and_wait(0))) << "the child did not die by SIGKILL";

  std::vector<Msg> expected;
  for (std::uint64_t w = 0; w < flushed_windows; ++w)
    for (Msg& m : window_messages(w)) expected.push_back(std::move(m));
  TraceReader reader(file);
  expect_trace_holds(reader, expected);
  EXPECT_EQ(reader.metadata().fields, sample_metadata().fields);
}

// Killed at an arbitrary moment (also inside a flush), the file still opens
// and holds a prefix of the recorded windows, every payload intact.
TEST_F(TraceCrash, KillAtAnyMomentLeavesAReadablePrefix) {
  std::vector<std::vector<Msg>> windows;  // made before the fork, for child and parent
  for (std::uint64_t w = 0; w < 50; ++w) windows.push_back(window_messages(w));
  for (int delay_ms : {5, 20, 60}) {
    const std::string file = path("crash-" + std::to_string(delay_ms) + ".h5");
    Child child([&](Child& self) {
      TraceWriter writer(file, sample_metadata());
      self.signal_ready();
      for (std::uint64_t w = 0; w < 2000; ++w) {
        for (const Msg& m : windows[w % 50]) writer.record(m.header, m.payload.data());
        writer.flush();
      }
    });
    ASSERT_TRUE(child.started());
    ASSERT_TRUE(child.wait_ready()) << "the writer died before creating the file";
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    ASSERT_TRUE(killed_by_sigkill(child.kill_and_wait()));

    TraceReader reader(file);
    RecordProperty("messages_after_kill_at_" + std::to_string(delay_ms) + "_ms", static_cast<int>(reader.size()));
    for (std::size_t i = 0; i < reader.size(); ++i) {
      const Header& h = reader.header(i);
      ASSERT_LT(h.sync_point, windows.size()) << "message " << i;
      expect_same_header(h, windows[h.sync_point][i % 3].header, i);
      ASSERT_EQ(pfc::protocol::checksum(reader.payload(i).data(), h.payload_bytes), h.payload_checksum)
          << "message " << i << " after a kill at " << delay_ms << " ms";
    }
  }
}

using TraceLive = TraceTest;

// A trace can be read while its writer is still running (SWMR reader).
TEST_F(TraceLive, ReadWhileTheWriterRuns) {
  const std::string file = path("live.h5");
  Child child([&](Child& self) {
    TraceWriter writer(file, sample_metadata());
    for (const Msg& m : window_messages(0)) writer.record(m.header, m.payload.data());
    writer.flush();
    self.signal_ready();
    pause();
  });
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(child.wait_ready()) << "the writer died before its first flush";
  TraceReader reader(file);
  expect_trace_holds(reader, window_messages(0));
}

}  // namespace
