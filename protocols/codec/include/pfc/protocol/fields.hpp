#pragma once
// The coupling fields of protocols/fields.md, in code: each field's name, who
// produces and consumes it, the shape of its array and the meaning of each
// column, by name. Every participant spells field names and column indices
// through this header; tests/unit/test_fields_spec.cpp holds it and
// protocols/fields.md together.
//
// Header-only, plain C++17 and no dependency, so that OpenFOAM code
// (pfcFluidFoam, built with OpenFOAM's flags) includes it as any other.
//
// Use:
//   using pfc::protocol::fields::ParticleState;
//   participant.read(ParticleState::name);
//   const double* row = state + ParticleState::width * i;
//   const double r = row[ParticleState::radius];
#include <cstddef>
#include <cstring>

namespace pfc::protocol::fields {

// How a field's array is shaped (the "shape" column of protocols/fields.md).
enum class Layout {
  particle_rows,  // [N, width]: one row per particle, in the row order of particle_state
  tag_list,       // [M]: particle tags (f64); M may be 0
  single_row,     // [width]: one row for the whole window
};

// Each field: its wire name, producer and consumers (roles), layout, and an
// enum of its columns in order, whose last entry `width` is their number.
// `columns` names them as protocols/fields.md does.

struct ParticleState {
  static constexpr const char* name = "particle_state";
  static constexpr const char* producer = "dem";
  static constexpr const char* consumers = "fluid";
  static constexpr Layout layout = Layout::particle_rows;
  enum Column : std::size_t { tag, x, y, z, vx, vy, vz, radius, density, width };
  static constexpr const char* columns[width] = {"tag", "x", "y", "z", "vx", "vy", "vz", "radius", "density"};
};

struct ParticleForces {
  static constexpr const char* name = "particle_forces";
  static constexpr const char* producer = "fluid";
  static constexpr const char* consumers = "dem";
  static constexpr Layout layout = Layout::particle_rows;
  enum Column : std::size_t { fx, fy, fz, width };
  static constexpr const char* columns[width] = {"fx", "fy", "fz"};
};

struct ParticleDragImplicit {
  static constexpr const char* name = "particle_drag_implicit";
  static constexpr const char* producer = "fluid";
  static constexpr const char* consumers = "dem";
  static constexpr Layout layout = Layout::particle_rows;
  enum Column : std::size_t { ksl, ufx, ufy, ufz, width };
  static constexpr const char* columns[width] = {"Ksl", "ufx", "ufy", "ufz"};
};

struct ParticleRemovals {
  static constexpr const char* name = "particle_removals";
  static constexpr const char* producer = "fluid";
  static constexpr const char* consumers = "dem";
  static constexpr Layout layout = Layout::tag_list;
  enum Column : std::size_t { tag, width };
  static constexpr const char* columns[width] = {"tag"};
};

struct BodyKinematics {
  static constexpr const char* name = "body_kinematics";
  static constexpr const char* producer = "body";
  static constexpr const char* consumers = "fluid, dem";
  static constexpr Layout layout = Layout::single_row;
  enum Column : std::size_t { x, y, z, q0, q1, q2, q3, vx, vy, vz, wx, wy, wz, width };
  static constexpr const char* columns[width] = {"x",  "y",  "z",  "q0", "q1", "q2", "q3",
                                                 "vx", "vy", "vz", "wx", "wy", "wz"};
};

struct BodyTraction {
  static constexpr const char* name = "body_traction";
  static constexpr const char* producer = "fluid";
  static constexpr const char* consumers = "body";
  static constexpr Layout layout = Layout::single_row;
  enum Column : std::size_t { Fx, Fy, Fz, Tx, Ty, Tz, width };
  static constexpr const char* columns[width] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};
};

struct ContactForces {
  static constexpr const char* name = "contact_forces";
  static constexpr const char* producer = "dem";
  static constexpr const char* consumers = "body";
  static constexpr Layout layout = Layout::single_row;
  enum Column : std::size_t { Fx, Fy, Fz, Tx, Ty, Tz, width };
  static constexpr const char* columns[width] = {"Fx", "Fy", "Fz", "Tx", "Ty", "Tz"};
};

// Any field, for code that handles fields by name (the replay tool, messages).
struct FieldSpec {
  const char* name;
  const char* producer;
  const char* consumers;
  Layout layout;
  std::size_t width;
  const char* const* columns;  // `width` names
};

template <class Field>
constexpr FieldSpec spec_of() {
  return {Field::name, Field::producer, Field::consumers, Field::layout, Field::width, Field::columns};
}

// Every field of protocols/fields.md, in its order. A new field goes here and there.
inline constexpr FieldSpec kAll[] = {
    spec_of<ParticleState>(),  spec_of<ParticleForces>(), spec_of<ParticleDragImplicit>(), spec_of<ParticleRemovals>(),
    spec_of<BodyKinematics>(), spec_of<BodyTraction>(),   spec_of<ContactForces>(),
};

// The field called `name`, or nullptr (a case may couple fields of its own).
inline const FieldSpec* find(const char* name) {
  for (const FieldSpec& f : kAll)
    if (std::strcmp(f.name, name) == 0) return &f;
  return nullptr;
}

// The name of column `column` of an array of `field` (its element index modulo
// the width for rows), or nullptr when the field or column is unknown.
inline const char* column_name(const FieldSpec& field, std::size_t column) {
  return column < field.width ? field.columns[column] : nullptr;
}

}  // namespace pfc::protocol::fields
