// protocols/README.md is the specification: its layout tables (the header's and
// the checksum trailer's) are read here and every field of an encoded header
// and trailer must sit at the offset and size they give.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <map>
#include <regex>

#include "pfc/protocol/codec.hpp"

using namespace pfc::protocol;

namespace {
struct Row {
  std::size_t offset, size;
};

// The rows of the layout table in the README's section `## <section>`.
std::map<std::string, Row> layout_from_readme(const std::string& section) {
  std::ifstream in(std::string(PFC_SOURCE_DIR) + "/protocols/README.md");
  std::map<std::string, Row> rows;
  const std::regex row(R"(^\| (\d+) \| (\d+) \| (\w+) \| (\w+) \|)");
  bool inside = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) inside = line == "## " + section;
    std::smatch m;
    if (inside && std::regex_search(line, m, row)) rows[m[3]] = {std::stoul(m[1]), std::stoul(m[2])};
  }
  return rows;
}

std::uint64_t read_le(const std::byte* p, std::size_t size) {
  std::uint64_t v = 0;
  std::memcpy(&v, p, size);
  return v;
}
}  // namespace

TEST(ProtocolSpec, ReadmeLayoutMatchesTheCodecByteForByte) {
  const auto rows = layout_from_readme("Header layout");
  ASSERT_EQ(rows.size(), 19u) << "the layout table in protocols/README.md lost rows";
  std::size_t end = 0;
  for (const auto& [name, r] : rows) end = std::max(end, r.offset + r.size);
  EXPECT_EQ(end, kHeaderSize);

  std::vector<double> v(6, 2.0);
  Header h;
  h.kind = MessageKind::data;
  h.sender = 0x0102;
  h.receiver = 0x0304;
  h.field = 0x05060708;
  h.sync_point = 0x1122334455667788ull;
  h.time = 0.125;
  describe_payload(h, ElementType::f64, {2, 3}, v.data());
  std::byte wire[kHeaderSize];
  encode_header(h, wire);
  double time;
  std::memcpy(&time, wire + rows.at("time").offset, 8);

  EXPECT_EQ(read_le(wire + rows.at("magic").offset, 4), kMagic);
  EXPECT_EQ(read_le(wire + rows.at("version").offset, 2), kVersion);
  EXPECT_EQ(read_le(wire + rows.at("kind").offset, 2), 4u);
  EXPECT_EQ(read_le(wire + rows.at("sender").offset, 2), 0x0102u);
  EXPECT_EQ(read_le(wire + rows.at("receiver").offset, 2), 0x0304u);
  EXPECT_EQ(read_le(wire + rows.at("field").offset, 4), 0x05060708u);
  EXPECT_EQ(read_le(wire + rows.at("sync_point").offset, 8), 0x1122334455667788ull);
  EXPECT_EQ(time, 0.125);
  EXPECT_EQ(read_le(wire + rows.at("element_type").offset, 1), 5u);
  EXPECT_EQ(read_le(wire + rows.at("rank").offset, 1), 2u);
  EXPECT_EQ(read_le(wire + rows.at("shape0").offset, 8), 2u);
  EXPECT_EQ(read_le(wire + rows.at("shape1").offset, 8), 3u);
  EXPECT_EQ(read_le(wire + rows.at("shape2").offset, 8), 0u);
  EXPECT_EQ(read_le(wire + rows.at("payload_bytes").offset, 8), 48u);
  EXPECT_EQ(read_le(wire + rows.at("payload_checksum").offset, 8), checksum(v.data(), 48));
  EXPECT_EQ(read_le(wire + rows.at("header_checksum").offset, 8), checksum(wire, 88));
  EXPECT_EQ(rows.at("header_checksum").offset, 88u);
}

TEST(ProtocolSpec, ReadmeTrailerLayoutMatchesTheCodec) {
  const auto rows = layout_from_readme("Checksum trailer");
  ASSERT_EQ(rows.size(), 3u) << "the trailer table in protocols/README.md lost rows";
  std::size_t end = 0;
  for (const auto& [name, r] : rows) end = std::max(end, r.offset + r.size);
  EXPECT_EQ(end, kTrailerSize);
  std::byte t[kTrailerSize];
  encode_trailer(0x0102030405060708ull, t);
  EXPECT_EQ(read_le(t + rows.at("magic").offset, 4), kTrailerMagic);
  EXPECT_EQ(read_le(t + rows.at("reserved").offset, 4), 0u);
  EXPECT_EQ(read_le(t + rows.at("payload_checksum").offset, 8), 0x0102030405060708ull);
}
