#include "body_wall_mesh.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

// LIGGGHTS 3.8 (Debian libliggghts-dev), used unmodified.
#include <domain.h>
#include <fix.h>
#include <fix_mesh_surface.h>
#include <fix_property_global.h>
#include <lammps.h>
#include <modify.h>
#include <tri_mesh.h>

#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::dem {
namespace {

constexpr const char* kRatesFix = "pfc_body_rates";
constexpr const char* kRateNames[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};

LAMMPS_NS::LAMMPS* lammps(Liggghts& l) { return static_cast<LAMMPS_NS::LAMMPS*>(l.instance()); }
LAMMPS_NS::FixMeshSurface* mesh_fix(void* p) { return static_cast<LAMMPS_NS::FixMeshSurface*>(p); }

}  // namespace

BodyWallMesh::BodyWallMesh(Liggghts& lmp, Context context) : lmp_(lmp), context_(std::move(context)) {
  auto* modify = lammps(lmp_)->modify;
  const int index = modify->find_fix(context_.fix.c_str());
  if (index < 0)
    throw UserError(fmt::format(
        "participant '{}': the mesh fix `{}` ({}, named by --body-mesh {}) no longer exists once the script {} has "
        "run: remove the `unfix {}` from the script; pfc-liggghts moves the body's mesh and reads the particles' "
        "force on it during the coupled windows",
        context_.participant, context_.fix, context_.where, context_.fix, context_.script, context_.fix));
  auto* fix = dynamic_cast<LAMMPS_NS::FixMeshSurface*>(modify->fix[index]);
  if (!fix)
    throw UserError(fmt::format(
        "participant '{}': the fix `{}` ({}, named by --body-mesh {}) is a `{}` fix, not a surface mesh: the body "
        "is a `fix {} all mesh/surface/stress file <body>.stl type 1 reference_point X Y Z` in {}",
        context_.participant, context_.fix, context_.where, context_.fix, modify->fix[index]->style, context_.fix,
        context_.script));
  fix_ = fix;
  start_nodes_ = nodes();
  PFC_ASSERT(!start_nodes_.empty(), "mesh fix {} has no triangles", context_.fix);
  Vector3d lo = start_nodes_.front(), hi = lo;
  for (const auto& p : start_nodes_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  size_ = (hi - lo).maxCoeff();
  check_inside_box();
}

std::vector<Vector3d> BodyWallMesh::nodes() const {
  auto* mesh = mesh_fix(fix_)->triMesh();
  std::vector<Vector3d> out;
  const int n = mesh->sizeLocal();  // serial LIGGGHTS: all triangles are local, ghosts follow them
  out.reserve(static_cast<std::size_t>(n) * 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 3; ++j) {
      double p[3];
      mesh->node(i, j, p);
      out.emplace_back(p[0], p[1], p[2]);
    }
  return out;
}

Vector3d BodyWallMesh::reference_point() const {
  auto* fix = mesh_fix(fix_);
  return {fix->compute_vector(6), fix->compute_vector(7), fix->compute_vector(8)};
}

std::array<double, 6> BodyWallMesh::force_and_torque() const {
  auto* fix = mesh_fix(fix_);
  std::array<double, 6> out{};
  for (int i = 0; i < 6; ++i) out[static_cast<std::size_t>(i)] = fix->compute_vector(i);
  return out;
}

void BodyWallMesh::check_inside_box() const {
  const auto box = lmp_.box();
  const char* axis = "xyz";
  for (int d = 0; d < 3; ++d) {
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& p : start_nodes_) {
      lo = std::min(lo, p[d]);
      hi = std::max(hi, p[d]);
    }
    // A node on a face (to round-off) is lost as soon as the mesh moves.
    const double margin = 1e-9 * (box.hi[d] - box.lo[d]);
    if (lo > box.lo[d] + margin && hi < box.hi[d] - margin) continue;
    throw UserError(fmt::format(
        "participant '{}': the body mesh `{}` ({}, file {}) spans {} = {:.9g} to {:.9g} m, {} the simulation box "
        "({:.9g} to {:.9g} m) of {}: LIGGGHTS loses mesh elements on or beyond a box face as soon as the mesh "
        "moves. Make the box larger (region of create_box) or the mesh smaller, so that it lies inside the box "
        "with a margin (for a body across a periodic direction: slightly shorter than the box)",
        context_.participant, context_.fix, context_.where, context_.stl, axis[d], lo, hi,
        (lo < box.lo[d] - margin || hi > box.hi[d] + margin) ? "beyond" : "on a face of", box.lo[d], box.hi[d],
        context_.script));
  }
}

void BodyWallMesh::install_movers() {
  auto* lmp = lammps(lmp_);
  lmp_.command(fmt::format("fix {} all property/global {} vector 0 0 0 0 0 0", kRatesFix, kRatesFix));
  auto* rates = dynamic_cast<LAMMPS_NS::FixPropertyGlobal*>(lmp->modify->find_fix_id(kRatesFix));
  PFC_ASSERT(rates, "fix {} is not a property/global", kRatesFix);
  // Variables read it at every step: its values are valid at every step.
  rates->global_freq = 1;
  rates_ = rates;
  for (int i = 0; i < 6; ++i)
    lmp_.command(fmt::format("variable pfc_body_{} equal f_{}[{}]", kRateNames[i], kRatesFix, i + 1));
  const Vector3d c = reference_point();
  // Translation first: the rotations' origin then travels with the body.
  lmp_.command(
      fmt::format("fix pfc_body_move_v all move/mesh mesh {} linear/variable v_pfc_body_vx v_pfc_body_vy "
                  "v_pfc_body_vz",
                  context_.fix));
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  for (int a = 0; a < 3; ++a)
    lmp_.command(
        fmt::format("fix pfc_body_move_{} all move/mesh mesh {} rotate/variable origin {:.17g} {:.17g} "
                    "{:.17g} axis {} omega v_pfc_body_{}",
                    "xyz"[a], context_.fix, c.x(), c.y(), c.z(), axes[a], kRateNames[3 + a]));
}

void BodyWallMesh::average_force_over(int steps) {
  std::string line = fmt::format("fix pfc_body_force all ave/time 1 {} {}", steps, steps);
  for (int i = 1; i <= 6; ++i) line += fmt::format(" f_{}[{}]", context_.fix, i);
  lmp_.command(line);
  average_ = lammps(lmp_)->modify->find_fix_id("pfc_body_force");
  PFC_ASSERT(average_, "fix pfc_body_force was not created");
}

void BodyWallMesh::setup() { lmp_.command("run 0 post no"); }

std::array<double, 6> BodyWallMesh::mean_force_and_torque() const {
  PFC_ASSERT(average_, "mean_force_and_torque without average_force_over on {}", context_.fix);
  auto* fix = static_cast<LAMMPS_NS::Fix*>(average_);
  std::array<double, 6> out{};
  for (int i = 0; i < 6; ++i) out[static_cast<std::size_t>(i)] = fix->compute_vector(i);
  return out;
}

void BodyWallMesh::set_rates(const WindowRates& r) {
  PFC_ASSERT(rates_, "set_rates on the fixed mesh {}", context_.fix);
  // The fix's own storage, which f_pfc_body_rates[i] reads (compute_vector):
  // no input line, no variable redefined.
  auto* values = const_cast<double*>(static_cast<LAMMPS_NS::FixPropertyGlobal*>(rates_)->get_values());
  for (int i = 0; i < 3; ++i) {
    values[i] = r.v[i];
    values[3 + i] = r.omega[i];
  }
}

bool BodyWallMesh::check_no_particle_inside(const StateRows& state) const {
  std::vector<Triangle> triangles;
  for (std::size_t i = 0; i + 2 < start_nodes_.size(); i += 3)
    triangles.push_back({start_nodes_[i], start_nodes_[i + 1], start_nodes_[i + 2]});
  if (open_edges(triangles) != 0) return false;
  const ClosedSurface surface(std::move(triangles));
  using pfc::protocol::fields::ParticleState;
  std::size_t inside = 0;
  const double* first = nullptr;
  for (std::size_t i = 0; i < state.rows; ++i) {
    const double* row = state.row(i);
    if (!surface.contains({row[ParticleState::x], row[ParticleState::y], row[ParticleState::z]})) continue;
    if (!first) first = row;
    ++inside;
  }
  if (inside == 0) return true;
  throw UserError(fmt::format(
      "participant '{}': {} of {} particles have their centres inside the body mesh `{}` ({}, file {}) at the "
      "first window, the first tag {} at x, y, z = {:.6g}, {:.6g}, {:.6g} m: the body's volume holds no particle. "
      "Insert the particles outside the body in {} (an insertion region that leaves out the body, or insertion "
      "after the mesh and its fix wall/gran exist, with overlapcheck yes)",
      context_.participant, inside, state.rows, context_.fix, context_.where, context_.stl,
      static_cast<long long>(first[ParticleState::tag]), first[ParticleState::x], first[ParticleState::y],
      first[ParticleState::z], context_.script));
}

}  // namespace pfc::dem
