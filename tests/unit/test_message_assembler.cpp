// MessageAssembler: whole messages from the interleaved frames of several
// senders (a participant receives from the coupler and its peers at once),
// payload in the header's frame or in chunks, and every malformed case refused.
#include <gtest/gtest.h>

#include <cstring>
#include <map>
#include <memory>
#include <vector>

#include "../../core/transport/mpi_trace_copies.hpp"  // internal to the MPI transport
#include "pfc/protocol/codec.hpp"
#include "pfc/transport/buffer_pool.hpp"
#include "pfc/transport/hash_worker.hpp"
#include "pfc/transport/message_assembler.hpp"

namespace {

using pfc::protocol::DecodeError;
using pfc::protocol::ElementType;
using pfc::protocol::Header;
using pfc::protocol::MessageKind;
using pfc::transport::MessageAssembler;

Header data_header(std::uint16_t sender, const std::vector<double>& values, std::uint64_t window = 0) {
  Header h;
  h.kind = MessageKind::data;
  h.sender = sender;
  h.receiver = 9;
  h.field = 1;
  h.sync_point = window;
  pfc::protocol::describe_payload(h, ElementType::f64, {values.size()}, values.data());
  return h;
}

std::vector<std::byte> header_frame(const Header& h, const void* inline_payload = nullptr) {
  std::vector<std::byte> f(pfc::protocol::kHeaderSize + (inline_payload ? h.payload_bytes : 0));
  pfc::protocol::encode_header(h, f.data());
  if (inline_payload) std::memcpy(f.data() + pfc::protocol::kHeaderSize, inline_payload, h.payload_bytes);
  return f;
}

// Feeds one frame as a transport does: place, copy, arrived.
bool feed(MessageAssembler& a, std::size_t source, const void* bytes, std::size_t size,
          const pfc::transport::PayloadSink& sink, Header& out) {
  std::memcpy(a.place(source, size), bytes, size);
  return a.arrived(source, size, sink, out);
}

TEST(MessageAssembler, InterleavedChunksOfTwoSendersArriveWhole) {
  MessageAssembler a({0, 1, pfc::protocol::kCoupler});
  std::vector<double> x(300), y(500);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 1.5 * i;
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = -2.0 * i;
  std::map<std::uint16_t, std::vector<std::byte>> buffers;
  auto sink = [&](const Header& h) {
    buffers[h.sender].resize(h.payload_bytes);
    return buffers[h.sender].data();
  };
  const Header hx = data_header(0, x), hy = data_header(1, y);
  Header got;
  const auto fx = header_frame(hx), fy = header_frame(hy);
  EXPECT_FALSE(feed(a, 0, fx.data(), fx.size(), sink, got));
  EXPECT_FALSE(feed(a, 1, fy.data(), fy.size(), sink, got));
  // Chunks of 1000 bytes, alternating between the senders.
  const auto* px = reinterpret_cast<const std::byte*>(x.data());
  const auto* py = reinterpret_cast<const std::byte*>(y.data());
  std::size_t ox = 0, oy = 0;
  int completed = 0;
  while (ox < hx.payload_bytes || oy < hy.payload_bytes) {
    if (ox < hx.payload_bytes) {
      const std::size_t n = std::min<std::size_t>(1000, hx.payload_bytes - ox);
      if (feed(a, 0, px + ox, n, sink, got)) {
        ++completed;
        EXPECT_EQ(got.sender, 0);
      }
      ox += n;
    }
    if (oy < hy.payload_bytes) {
      const std::size_t n = std::min<std::size_t>(1000, hy.payload_bytes - oy);
      if (feed(a, 1, py + oy, n, sink, got)) {
        ++completed;
        EXPECT_EQ(got.sender, 1);
      }
      oy += n;
    }
  }
  EXPECT_EQ(completed, 2);
  EXPECT_EQ(std::memcmp(buffers[0].data(), x.data(), hx.payload_bytes), 0);
  EXPECT_EQ(std::memcmp(buffers[1].data(), y.data(), hy.payload_bytes), 0);
}

TEST(MessageAssembler, PayloadInTheHeadersFrameIsOneMessage) {
  MessageAssembler a({0});
  const std::vector<double> x{1, 2, 3};
  std::vector<std::byte> out;
  auto sink = [&](const Header& h) {
    out.resize(h.payload_bytes);
    return out.data();
  };
  const Header h = data_header(0, x);
  const auto f = header_frame(h, x.data());
  Header got;
  EXPECT_TRUE(feed(a, 0, f.data(), f.size(), sink, got));
  EXPECT_EQ(got.payload_bytes, 24u);
  EXPECT_EQ(std::memcmp(out.data(), x.data(), 24), 0);
}

TEST(MessageAssembler, RefusesWhatDoesNotFit) {
  std::vector<std::byte> out(64);
  auto sink = [&](const Header&) { return out.data(); };
  Header got;
  const std::vector<double> x{1, 2, 3};
  {  // a first frame shorter than a header
    MessageAssembler a({0});
    const std::vector<std::byte> short_frame(40);
    EXPECT_THROW(feed(a, 0, short_frame.data(), short_frame.size(), sink, got), DecodeError);
  }
  {  // a sender that is not the connection's
    MessageAssembler a({0, 1});
    const auto f = header_frame(data_header(1, x), x.data());
    EXPECT_THROW(feed(a, 0, f.data(), f.size(), sink, got), DecodeError);
  }
  {  // payload in the header's frame, but fewer bytes than announced
    MessageAssembler a({0});
    auto f = header_frame(data_header(0, x), x.data());
    f.resize(f.size() - 8);
    EXPECT_THROW(feed(a, 0, f.data(), f.size(), sink, got), DecodeError);
  }
  {  // a chunk beyond the announced payload
    MessageAssembler a({0});
    const auto f = header_frame(data_header(0, x));
    EXPECT_FALSE(feed(a, 0, f.data(), f.size(), sink, got));
    EXPECT_THROW(a.place(0, 32), DecodeError);
  }
  {  // a corrupted chunk fails the checksum once the payload is in
    MessageAssembler a({0});
    const auto f = header_frame(data_header(0, x));
    EXPECT_FALSE(feed(a, 0, f.data(), f.size(), sink, got));
    std::vector<double> bad = x;
    bad[1] = 7;
    EXPECT_THROW(feed(a, 0, bad.data(), 24, sink, got), DecodeError);
  }
}

// A chunked payload whose checksum follows in a trailer, as the transports send
// data: small (hashed in place) and large (on the HashWorker, from
// kBackgroundHashBytes), with the header handed out carrying the checksum.
// A data header from sender 0 that announces a trailer; `sum` gets the checksum the trailer must carry.
Header trailer_header(const std::vector<double>& x, std::uint64_t& sum) {
  Header h = data_header(0, x);
  sum = h.payload_checksum;
  pfc::protocol::checksum_in_trailer(h);
  return h;
}

void expect_trailer_message_arrives(std::size_t doubles, std::size_t chunk_bytes) {
  MessageAssembler a({0});
  std::vector<double> x(doubles);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.25 * i - 3;
  std::uint64_t sum = 0;
  const Header h = trailer_header(x, sum);
  std::vector<double> out(doubles);
  auto sink = [&](const Header&) { return reinterpret_cast<std::byte*>(out.data()); };
  Header got;
  const auto f = header_frame(h);
  EXPECT_FALSE(feed(a, 0, f.data(), f.size(), sink, got));
  const auto* p = reinterpret_cast<const std::byte*>(x.data());
  for (std::size_t o = 0; o < h.payload_bytes; o += chunk_bytes)
    EXPECT_FALSE(feed(a, 0, p + o, std::min(chunk_bytes, h.payload_bytes - o), sink, got)) << "at byte " << o;
  std::byte t[pfc::protocol::kTrailerSize];
  pfc::protocol::encode_trailer(sum, t);
  ASSERT_TRUE(feed(a, 0, t, sizeof t, sink, got));
  EXPECT_EQ(got.payload_checksum, sum);
  EXPECT_EQ(got.flags, 0);
  EXPECT_EQ(std::memcmp(out.data(), x.data(), h.payload_bytes), 0);
}

TEST(MessageAssembler, ChecksumTrailerCompletesASmallChunkedMessage) { expect_trailer_message_arrives(5000, 4096); }

TEST(MessageAssembler, ChecksumTrailerCompletesALargeMessageHashedOnTheWorker) {
  static_assert(pfc::transport::kBackgroundHashBytes < 8 * 1500000);
  expect_trailer_message_arrives(1500000, std::size_t{1} << 20);
}

TEST(MessageAssembler, RefusesABadOrMissingTrailer) {
  for (const std::size_t doubles : {std::size_t{64}, std::size_t{1} << 20}) {  // in place, on the worker
    std::vector<double> x(doubles, 1.0);
    std::uint64_t sum = 0;
    const Header h = trailer_header(x, sum);
    std::vector<double> out(doubles);
    auto sink = [&](const Header&) { return reinterpret_cast<std::byte*>(out.data()); };
    const auto f = header_frame(h);
    Header got;
    {  // the next message's header where the trailer belongs
      MessageAssembler a({0});
      EXPECT_FALSE(feed(a, 0, f.data(), f.size(), sink, got));
      EXPECT_FALSE(feed(a, 0, x.data(), h.payload_bytes, sink, got));
      EXPECT_THROW(feed(a, 0, f.data(), f.size(), sink, got), DecodeError);
    }
    {  // a trailer whose checksum does not match the payload
      MessageAssembler a({0});
      EXPECT_FALSE(feed(a, 0, f.data(), f.size(), sink, got));
      EXPECT_FALSE(feed(a, 0, x.data(), h.payload_bytes, sink, got));
      std::byte t[pfc::protocol::kTrailerSize];
      pfc::protocol::encode_trailer(sum ^ 1, t);
      try {
        feed(a, 0, t, sizeof t, sink, got);
        FAIL() << "a wrong trailer checksum was accepted";
      } catch (const DecodeError& e) {
        EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
      }
    }
    {  // given up half-way: the assembler waits for its worker before the buffer goes
      auto a = std::make_unique<MessageAssembler>(std::vector<std::uint16_t>{0});
      EXPECT_FALSE(feed(*a, 0, f.data(), f.size(), sink, got));
      EXPECT_FALSE(feed(*a, 0, x.data(), h.payload_bytes / 2, sink, got));
      a.reset();
    }
  }
}

TEST(HashWorker, InterleavedJobsGiveTheOneShotChecksums) {
  pfc::transport::HashWorker w;
  std::vector<std::byte> x(3 << 20), y(5 << 20);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<std::byte>(i * 7);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = static_cast<std::byte>(i * 13 + 1);
  auto jx = w.start(), jy = w.start();
  const std::size_t c = 1 << 20;
  for (std::size_t o = 0; o < y.size(); o += c) {
    if (o < x.size()) w.add(jx, x.data() + o, std::min(c, x.size() - o));
    w.add(jy, y.data() + o, std::min(c, y.size() - o));
  }
  EXPECT_EQ(w.digest(jx), pfc::protocol::checksum(x.data(), x.size()));
  EXPECT_EQ(w.digest(jy), pfc::protocol::checksum(y.data(), y.size()));
}

TEST(BufferPool, ReusesReturnedBlocksAndKeepsABoundedNumber) {
  pfc::transport::BufferPool pool(4096, 2);
  std::byte* first = nullptr;
  {
    auto a = pool.take();
    first = a.get();
  }
  EXPECT_EQ(pool.take().get(), first) << "a returned block is handed out again";
  auto a = pool.take(), b = pool.take(), c = pool.take();
  EXPECT_NE(a.get(), b.get());
  EXPECT_NE(b.get(), c.get());
}

}  // namespace

// The MPI transport's batch of trace copies (core/transport/mpi_trace_copies.hpp):
// records of u32 length, u32 0, frame, padding to 8 bytes.
namespace {
void put_record(std::vector<std::byte>& batch, const std::vector<std::byte>& frame, std::uint32_t reserved = 0) {
  const auto length = static_cast<std::uint32_t>(frame.size());
  const std::size_t at = batch.size();
  batch.resize(at + 8 + (frame.size() + 7) / 8 * 8);
  std::memcpy(batch.data() + at, &length, 4);
  std::memcpy(batch.data() + at + 4, &reserved, 4);
  std::memcpy(batch.data() + at + 8, frame.data(), frame.size());
}
pfc::transport::Frame frame_of(const std::vector<std::byte>& bytes) {
  return pfc::transport::Frame::copy_of(bytes.data(), bytes.size());
}
}  // namespace

TEST(MpiTraceBatch, SplitsIntoItsFramesAndRefusesMalformedRecords) {
  const std::vector<double> x{1, 2, 3}, y(101, 0.5);
  const auto fx = header_frame(data_header(0, x), x.data()), fy = header_frame(data_header(0, y), y.data());
  std::vector<std::byte> batch;
  put_record(batch, fx);
  put_record(batch, fy);
  const auto frames = pfc::transport::split_trace_batch(frame_of(batch));
  ASSERT_EQ(frames.size(), 2u);
  EXPECT_EQ(frames[0].size(), fx.size());
  EXPECT_EQ(frames[1].size(), fy.size());
  EXPECT_EQ(std::memcmp(frames[1].data(), fy.data(), fy.size()), 0);

  auto truncated = batch;
  truncated.resize(batch.size() - 8);
  EXPECT_THROW(pfc::transport::split_trace_batch(frame_of(truncated)), DecodeError);
  std::vector<std::byte> bad_reserved;
  put_record(bad_reserved, fx, 7);
  EXPECT_THROW(pfc::transport::split_trace_batch(frame_of(bad_reserved)), DecodeError);
  auto tail = batch;
  tail.resize(batch.size() + 4);  // less than a record head after the last record
  try {
    pfc::transport::split_trace_batch(frame_of(tail));
    FAIL() << "a batch with trailing bytes was accepted";
  } catch (const DecodeError& e) {
    EXPECT_NE(std::string(e.what()).find("ends inside a record head"), std::string::npos) << e.what();
  }
}
