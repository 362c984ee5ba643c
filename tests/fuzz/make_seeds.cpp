// Writes the seed corpus of every fuzz target into OUT/<target>/: valid inputs
// made by the real codec, the transports' framing and the trace layout, and
// the project's case files, so each fuzzer starts from what pfc really reads.
//   pfc_fuzz_seeds OUT [case files...]
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/handshake.hpp"
#include "trace_layout.hpp"

namespace {
namespace fs = std::filesystem;
namespace pp = pfc::protocol;
using Bytes = std::vector<std::byte>;

fs::path out_dir;

void write_seed(const std::string& target, const std::string& name, const void* data, std::size_t size) {
  const fs::path dir = out_dir / target;
  fs::create_directories(dir);
  std::ofstream f(dir / name, std::ios::binary);
  f.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
  if (!f) {
    std::fprintf(stderr, "pfc_fuzz_seeds: cannot write %s\n", (dir / name).c_str());
    std::exit(1);
  }
}
void write_seed(const std::string& target, const std::string& name, const Bytes& b) {
  write_seed(target, name, b.data(), b.size());
}
void write_seed(const std::string& target, const std::string& name, const std::string& s) {
  write_seed(target, name, s.data(), s.size());
}

pp::Hello hello() {
  pp::Hello h;
  h.name = "fluid";
  h.role = "fluid";
  h.protocol_version = pp::kVersion;
  h.offers = {"particle_forces"};
  h.needs = {"particle_state"};
  h.case_hash = "0123456789abcdef";
  h.pid = 4242;
  h.host = "node1";
  h.data_endpoint = "ipc:///tmp/pfc-1/fluid.ipc";
  return h;
}

pp::Welcome welcome() {
  pp::Welcome w;
  w.participant_index = 1;
  w.fields = {{"particle_state", 0}, {"particle_forces", 1}};
  w.window = 1e-3;
  w.end_time = 0.05;
  w.num_windows = 50;
  w.substeps = 10;
  w.case_name = "fluidized_bed";
  w.peers = {{"fluid", "ipc:///tmp/pfc-1/fluid.ipc"}, {"dem", "ipc:///tmp/pfc-1/dem.ipc"}};
  w.inputs = {{0, 1, 0}};
  w.outputs = {{1, {1}}};
  w.trace = true;
  return w;
}

pp::Header control(pp::MessageKind kind, std::uint16_t sender, std::uint64_t sync_point = pp::kNoSyncPoint) {
  pp::Header h;
  h.kind = kind;
  h.sender = sender;
  h.receiver = pp::kCoupler;
  h.sync_point = sync_point;
  return h;
}

pp::Header text_message(pp::MessageKind kind, std::uint16_t sender, std::uint16_t receiver, const std::string& text) {
  pp::Header h;
  h.kind = kind;
  h.sender = sender;
  h.receiver = receiver;
  pp::describe_payload(h, pp::ElementType::u8, {text.size()}, text.data());
  return h;
}

pp::Header data_message(std::uint16_t sender, const std::vector<double>& values, std::uint64_t window) {
  pp::Header h;
  h.kind = pp::MessageKind::data;
  h.sender = sender;
  h.receiver = 1;
  h.field = 0;
  h.sync_point = window;
  h.time = 1e-3 * static_cast<double>(window);
  pp::describe_payload(h, pp::ElementType::f64, {values.size() / 3, 3}, values.data());
  return h;
}

Bytes header_bytes(const pp::Header& h) {
  Bytes b(pp::kHeaderSize);
  pp::encode_header(h, b.data());
  return b;
}
Bytes trailer_bytes(std::uint64_t checksum) {
  Bytes b(pp::kTrailerSize);
  pp::encode_trailer(checksum, b.data());
  return b;
}

// The assembler fuzzer's input: frames as [source u8][length u16 LE][bytes].
void add_frame(Bytes& input, std::uint8_t source, const void* data, std::size_t size) {
  input.push_back(std::byte{source});
  input.push_back(static_cast<std::byte>(size & 0xFF));
  input.push_back(static_cast<std::byte>(size >> 8));
  const auto* p = static_cast<const std::byte*>(data);
  input.insert(input.end(), p, p + size);
}
void add_frame(Bytes& input, std::uint8_t source, const Bytes& frame) {
  add_frame(input, source, frame.data(), frame.size());
}

void decoder_seeds() {
  const std::string hello_json = pp::encode_hello(hello()), welcome_json = pp::encode_welcome(welcome());
  const std::vector<double> values = {0.1, 0.2, 0.3, -1.5, 2.5, 1e-9};
  const pp::Header hh = text_message(pp::MessageKind::hello, 0, pp::kCoupler, hello_json);
  const pp::Header hw = text_message(pp::MessageKind::welcome, pp::kCoupler, 0, welcome_json);
  const pp::Header hd = data_message(0, values, 3);
  const pp::Header he = text_message(pp::MessageKind::error, 1, pp::kCoupler, "participant 'dem' failed: out of range");
  write_seed("decoder", "hello", pp::encode_message(hh, hello_json.data()));
  write_seed("decoder", "welcome", pp::encode_message(hw, welcome_json.data()));
  write_seed("decoder", "data", pp::encode_message(hd, values.data()));
  write_seed("decoder", "error", pp::encode_message(he, "participant 'dem' failed: out of range"));
  write_seed("decoder", "ack", pp::encode_message(control(pp::MessageKind::ack, 1, 7), nullptr));
  write_seed("decoder", "bye", pp::encode_message(control(pp::MessageKind::bye, 0), nullptr));
  write_seed("decoder", "hello_json", hello_json);
}

void trailer_seeds() {
  const std::vector<double> values(64, 0.25);
  pp::Header h = data_message(0, values, 1);
  const std::uint64_t sum = h.payload_checksum;
  pp::checksum_in_trailer(h);
  Bytes input = header_bytes(h);
  const Bytes t = trailer_bytes(sum);
  input.insert(input.end(), t.begin(), t.end());
  write_seed("trailer", "data_with_trailer", input);
  write_seed("trailer", "trailer_only", t);
}

void welcome_seeds() {
  write_seed("welcome", "welcome", pp::encode_welcome(welcome()));
  pp::Welcome lone;
  lone.window = 0.5;
  lone.end_time = 1;
  lone.num_windows = 2;
  lone.case_name = "dummy";
  write_seed("welcome", "welcome_minimal", pp::encode_welcome(lone));
  write_seed("welcome", "hello", pp::encode_hello(hello()));
}

void assembler_seeds() {
  std::vector<double> x(300), y(200);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 * static_cast<double>(i);
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = -1.0 * static_cast<double>(i);
  const pp::Header hx = data_message(0, x, 0), hy = data_message(1, y, 0);
  const auto* px = reinterpret_cast<const std::byte*>(x.data());
  const auto* py = reinterpret_cast<const std::byte*>(y.data());

  Bytes inline_message;  // header and payload in one frame, then a control message of the coupler
  add_frame(inline_message, 0, pp::encode_message(hx, x.data()));
  add_frame(inline_message, 2, pp::encode_message(control(pp::MessageKind::advance, pp::kCoupler, 0), nullptr));
  write_seed("assembler", "inline", inline_message);

  Bytes chunked;  // header frame, then chunks of 1000 bytes, the two senders interleaved
  add_frame(chunked, 0, header_bytes(hx));
  add_frame(chunked, 1, header_bytes(hy));
  for (std::size_t ox = 0, oy = 0; ox < hx.payload_bytes || oy < hy.payload_bytes;) {
    const std::size_t nx = std::min<std::size_t>(1000, hx.payload_bytes - ox);
    const std::size_t ny = std::min<std::size_t>(1000, hy.payload_bytes - oy);
    if (nx > 0) add_frame(chunked, 0, px + ox, nx);
    if (ny > 0) add_frame(chunked, 1, py + oy, ny);
    ox += nx;
    oy += ny;
  }
  write_seed("assembler", "chunked_interleaved", chunked);

  Bytes with_trailer;  // chunks, then the checksum trailer
  pp::Header ht = hx;
  pp::checksum_in_trailer(ht);
  add_frame(with_trailer, 0, header_bytes(ht));
  add_frame(with_trailer, 0, px, 1200);
  add_frame(with_trailer, 0, px + 1200, hx.payload_bytes - 1200);
  add_frame(with_trailer, 0, trailer_bytes(hx.payload_checksum));
  write_seed("assembler", "chunked_trailer", with_trailer);
}

void trace_seeds() {
  namespace detail = pfc::trace::detail;
  const std::string text = std::string(detail::kFormat) + "\nfluidized_bed\n0123456789abcdef\nname: fluidized_bed\n" +
                           "fluid,dem\nparticle_state,particle_forces";
  std::vector<pp::Header> headers = {control(pp::MessageKind::hello, 0),     control(pp::MessageKind::hello, 1),
                                     data_message(1, {1, 2, 3, 4, 5, 6}, 0), control(pp::MessageKind::ack, 1, 0),
                                     data_message(0, {0.5, 0.5, 0.5}, 0),    control(pp::MessageKind::ack, 0, 0)};
  std::vector<detail::Row> rows;
  std::uint64_t offset = 0;
  for (std::size_t i = 0; i < headers.size(); ++i) {
    rows.push_back(detail::make_row(headers[i], i, offset));
    offset += headers[i].payload_bytes;
  }
  for (const std::uint8_t variant : {0, 2, 8, 16}) {
    Bytes input = {std::byte{variant}, static_cast<std::byte>(text.size() & 0xFF),
                   static_cast<std::byte>(text.size() >> 8)};
    input.insert(input.end(), reinterpret_cast<const std::byte*>(text.data()),
                 reinterpret_cast<const std::byte*>(text.data()) + text.size());
    input.push_back(static_cast<std::byte>(offset & 0xFF));
    input.push_back(static_cast<std::byte>(offset >> 8));
    const auto* r = reinterpret_cast<const std::byte*>(rows.data());
    input.insert(input.end(), r, r + rows.size() * sizeof(detail::Row));
    write_seed("trace_reader", "trace_variant_" + std::to_string(variant), input);
  }
}

void case_seeds(int argc, char** argv) {
  for (int i = 2; i < argc; ++i) {
    std::ifstream f(argv[i], std::ios::binary);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (!f && !f.eof()) {
      std::fprintf(stderr, "pfc_fuzz_seeds: cannot read %s\n", argv[i]);
      std::exit(1);
    }
    const fs::path p(argv[i]);
    write_seed("case_config", p.parent_path().filename().string() + "_" + p.filename().string(), text);
  }
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: pfc_fuzz_seeds OUT_DIR [case files...]\n");
    return 2;
  }
  out_dir = argv[1];
  decoder_seeds();
  trailer_seeds();
  welcome_seeds();
  assembler_seeds();
  trace_seeds();
  case_seeds(argc, argv);
  return 0;
}
