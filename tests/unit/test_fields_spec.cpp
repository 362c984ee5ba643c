// protocols/fields.md is the specification of the coupling fields; its table is
// read here and must say exactly what pfc/protocol/fields.hpp says (the header
// every participant takes field names and column indices from): the same
// fields, producers, consumers, shapes and column names in order.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include "pfc/protocol/fields.hpp"

namespace fields = pfc::protocol::fields;

namespace {

struct Row {
  std::string flow;   // "producer -> consumers"
  std::string shape;  // "[N, 8]", "[M]", "[13]"
  std::vector<std::string> columns;
};

// The rows of the field table of protocols/fields.md, by field name.
std::map<std::string, Row> table_from_fields_md() {
  std::ifstream in(std::string(PFC_SOURCE_DIR) + "/protocols/fields.md");
  EXPECT_TRUE(in) << "cannot read protocols/fields.md";
  std::map<std::string, Row> rows;
  // | `name` | producer -> consumers | shape | columns | meaning |
  const std::regex row(R"(^\| `(\w+)` \| ([^|]+?) \| ([^|]+?) \| ([^|]+?) \| [^|]+ \|$)");
  const std::regex backticked("`([^`]+)`");
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    Row r{m[2], m[3], {}};
    const std::string cell = m[4];
    for (auto it = std::sregex_iterator(cell.begin(), cell.end(), backticked); it != std::sregex_iterator(); ++it)
      r.columns.push_back((*it)[1]);
    EXPECT_TRUE(rows.emplace(m[1], r).second) << "field " << m[1] << " appears twice in protocols/fields.md";
  }
  return rows;
}

// The shape as protocols/fields.md writes it, from the header's layout rule.
std::string shape_of(const fields::FieldSpec& f) {
  switch (f.layout) {
    case fields::Layout::particle_rows: return "[N, " + std::to_string(f.width) + "]";
    case fields::Layout::tag_list: return "[M]";
    case fields::Layout::single_row: return "[" + std::to_string(f.width) + "]";
  }
  return "?";
}

}  // namespace

TEST(FieldsSpec, EveryFieldOfTheHeaderIsInFieldsMdAsTheHeaderSays) {
  const auto table = table_from_fields_md();
  for (const fields::FieldSpec& f : fields::kAll) {
    SCOPED_TRACE(f.name);
    const auto it = table.find(f.name);
    ASSERT_NE(it, table.end()) << "fields.hpp has field " << f.name << ", protocols/fields.md does not";
    const Row& r = it->second;
    EXPECT_EQ(r.flow, std::string(f.producer) + " -> " + f.consumers);
    EXPECT_EQ(r.shape, shape_of(f));
    EXPECT_EQ(r.columns, std::vector<std::string>(f.columns, f.columns + f.width));
  }
}

TEST(FieldsSpec, EveryFieldOfFieldsMdIsInTheHeader) {
  const auto table = table_from_fields_md();
  ASSERT_GE(table.size(), 7u) << "the field table of protocols/fields.md lost rows (or its format changed)";
  for (const auto& [name, row] : table)
    EXPECT_NE(fields::find(name.c_str()), nullptr)
        << "protocols/fields.md has field " << name << ", fields.hpp does not";
  EXPECT_EQ(table.size(), std::size(fields::kAll));
}

// The named columns are the indices the participants use: the enum order is
// the order of `columns`, and the width is their number.
TEST(FieldsSpec, ColumnIndicesFollowTheColumnNames) {
  using fields::ParticleState;
  EXPECT_STREQ(ParticleState::columns[ParticleState::tag], "tag");
  EXPECT_STREQ(ParticleState::columns[ParticleState::x], "x");
  EXPECT_STREQ(ParticleState::columns[ParticleState::vx], "vx");
  EXPECT_STREQ(ParticleState::columns[ParticleState::vz], "vz");
  EXPECT_STREQ(ParticleState::columns[ParticleState::radius], "radius");
  EXPECT_STREQ(fields::ParticleForces::columns[fields::ParticleForces::fz], "fz");
  EXPECT_STREQ(fields::ParticleDragImplicit::columns[fields::ParticleDragImplicit::ksl], "Ksl");
  EXPECT_STREQ(fields::ParticleDragImplicit::columns[fields::ParticleDragImplicit::ufx], "ufx");
  EXPECT_STREQ(fields::BodyKinematics::columns[fields::BodyKinematics::q0], "q0");
  EXPECT_STREQ(fields::BodyKinematics::columns[fields::BodyKinematics::wz], "wz");
  EXPECT_STREQ(fields::BodyTraction::columns[fields::BodyTraction::Tz], "Tz");
  EXPECT_STREQ(fields::ContactForces::columns[fields::ContactForces::Fx], "Fx");
  const fields::FieldSpec* state = fields::find("particle_state");
  ASSERT_NE(state, nullptr);
  EXPECT_STREQ(fields::column_name(*state, ParticleState::radius), "radius");
  EXPECT_EQ(fields::column_name(*state, ParticleState::width), nullptr);
  EXPECT_EQ(fields::find("no_such_field"), nullptr);
}
