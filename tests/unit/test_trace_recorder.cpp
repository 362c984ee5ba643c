// TraceRecorder: messages handed over (as shared frames) are written by its own
// thread in the order given, flushed where flush() was queued, and a writer
// failure comes back to the coupler's thread.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "pfc/core/user_error.hpp"
#include "pfc/protocol/codec.hpp"
#include "pfc/trace/trace_reader.hpp"
#include "pfc/trace/trace_recorder.hpp"
#include "pfc/trace/trace_writer.hpp"

namespace {

namespace fs = std::filesystem;
using pfc::protocol::ElementType;
using pfc::protocol::Header;
using pfc::protocol::MessageKind;
using pfc::transport::Frame;

TEST(TraceRecorder, WritesEveryMessageInOrderOnItsThread) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-recorder-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string file = (dir / "trace.h5").string();
  pfc::trace::TraceMetadata meta;
  meta.case_name = "recorder";
  meta.case_hash = "0123456789abcdef";
  meta.participants = {"a", "b"};
  meta.fields = {"x"};
  meta.window = 1e-3;
  std::vector<std::vector<double>> sent;
  {
    pfc::trace::TraceWriter writer(file, meta);
    pfc::trace::TraceRecorder recorder(writer, 64 << 10);  // a small bound: record() must wait for the thread
    for (int k = 0; k < 50; ++k) {
      std::vector<double> values(1000 + k);
      for (std::size_t i = 0; i < values.size(); ++i) values[i] = k + 0.001 * i;
      Header h;
      h.kind = MessageKind::data;
      h.sender = 0;
      h.field = 0;
      h.sync_point = static_cast<std::uint64_t>(k);
      pfc::protocol::describe_payload(h, ElementType::f64, {values.size()}, values.data());
      // Two frames over one shared buffer, as the coupler hands over chunks.
      const Frame whole = Frame::copy_of(values.data(), h.payload_bytes);
      const std::size_t half = h.payload_bytes / 2;
      recorder.record(h, {Frame(whole.owner(), whole.data(), half),
                          Frame(whole.owner(), whole.data() + half, h.payload_bytes - half)});
      Header ack;
      ack.kind = MessageKind::ack;
      ack.sender = 1;
      ack.sync_point = static_cast<std::uint64_t>(k);
      recorder.record(ack, nullptr);
      recorder.flush();
      sent.push_back(std::move(values));
    }
    recorder.drain();
    EXPECT_EQ(writer.messages(), 100u);
  }
  pfc::trace::TraceReader reader(file);
  ASSERT_EQ(reader.size(), 100u);
  for (std::size_t k = 0; k < 50; ++k) {
    EXPECT_EQ(reader.header(2 * k).kind, MessageKind::data);
    EXPECT_EQ(reader.header(2 * k + 1).kind, MessageKind::ack);
    const auto payload = reader.payload(2 * k);
    ASSERT_EQ(payload.size(), sent[k].size() * sizeof(double));
    EXPECT_EQ(std::memcmp(payload.data(), sent[k].data(), payload.size()), 0) << "message " << 2 * k;
  }
  fs::remove_all(dir);
}

}  // namespace
