#include "particleCoupling.H"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_map>

#include "meshSearch.H"
#include "treeDataFace.H"
#include "pfc/core/user_error.hpp"
#include "pfc/models/drag_law.hpp"
#include "pfc/protocol/fields.hpp"

namespace pfc::fluid {
namespace {
using protocol::fields::ParticleDragImplicit;
using protocol::fields::ParticleForces;
using protocol::fields::ParticleState;
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kPi = 3.14159265358979323846;
double volume_of(double r) { return 4.0 / 3.0 * kPi * r * r * r; }
}  // namespace

ParticleCoupling::ParticleCoupling(const Foam::fvMesh& mesh, const Foam::dictionary& properties, double rho_f,
                                   double nu_f)
    : mesh_(mesh), rho_f_(rho_f), mu_f_(rho_f * nu_f) {
  drag_law_name_ = properties.getOrDefault<Foam::word>("dragLaw", "beetstra");
  void_fraction_name_ = properties.getOrDefault<Foam::word>("voidFractionModel", "centre");
  solid_fraction_max_ = properties.getOrDefault<Foam::scalar>("solidFractionMax", 0.64);
  if (!(solid_fraction_max_ > 0 && solid_fraction_max_ < 1))
    throw UserError(fmt::format("{}: solidFractionMax {} must lie in (0, 1); the paper uses 0.64",
                                properties.name().c_str(), solid_fraction_max_));
  drag_law_ = models::make_drag_law(drag_law_name_);
  void_fraction_ = make_void_fraction_model(void_fraction_name_, mesh, properties);
  const Foam::word interpolation = properties.getOrDefault<Foam::word>("interpolation", "cell");
  if (interpolation == "linear")
    linear_interpolation_ = true;
  else if (interpolation != "cell")
    throw UserError(fmt::format("{}: interpolation '{}' is unknown; use cell (the void fraction model's cell "
                                "weights) or linear (paper eqs. 12-13: cell value plus Gauss gradient times "
                                "the offset from the cell centre)",
                                properties.name().c_str(), interpolation.c_str()));
}

ParticleCoupling::~ParticleCoupling() = default;

std::vector<double> ParticleCoupling::outside_tags() const {
  std::vector<double> tags;
  for (std::size_t i = 0; i < cell_.size(); ++i)
    if (cell_[i] < 0) tags.push_back(particles_.tag[i]);
  return tags;
}

void ParticleCoupling::set_particles(const double* state, std::size_t n) {
  particles_.tag.resize(n);
  particles_.x.resize(n);
  particles_.v.resize(n);
  particles_.r.resize(n);
  particles_.density.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* row = state + ParticleState::width * i;
    particles_.tag[i] = row[ParticleState::tag];
    particles_.x[i] = Foam::vector(row[ParticleState::x], row[ParticleState::y], row[ParticleState::z]);
    particles_.v[i] = Foam::vector(row[ParticleState::vx], row[ParticleState::vy], row[ParticleState::vz]);
    particles_.r[i] = row[ParticleState::radius];
    particles_.density[i] = row[ParticleState::density];
  }
}

// Search from the cell of the previous window, then its neighbours, then the
// mesh's octree: particles move less than a cell per window in stable runs. All
// three use the current geometry: pointInCell the moved points, and OpenFOAM
// drops its cell octree when the mesh moves (polyMesh::movePoints), so findCell
// builds it again on the moved cells.
//
// A centre in no cell lies inside the body (between the DEM's wall mesh and the
// fluid's faceted patch, or where the body moved within the window) or beyond a
// wall. If the particle still reaches into the fluid, its centre within its
// radius of a boundary face, it goes to that face's cell: its volume and drag
// stay in the fluid, next to the surface, instead of vanishing from both. A
// particle farther away is outside (outsideParticles says what happens).
void ParticleCoupling::locate(CouplingReport& report) {
  const auto t0 = Clock::now();
  const std::size_t n = particles_.size();
  cell_.assign(n, -1);
  std::unique_ptr<Foam::meshSearch> boundary;  // built on the current mesh when first needed
  std::unordered_map<long long, Foam::label> now;
  now.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Foam::point& x = particles_.x[i];
    const auto tag = static_cast<long long>(particles_.tag[i]);
    Foam::label found = -1;
    const auto it = last_cell_.find(tag);
    if (it != last_cell_.end()) {
      const Foam::label c = it->second;
      if (mesh_.pointInCell(x, c)) {
        found = c;
      } else {
        for (const Foam::label nb : mesh_.cellCells()[c])
          if (mesh_.pointInCell(x, nb)) {
            found = nb;
            break;
          }
      }
    }
    if (found < 0) found = mesh_.findCell(x);
    if (found < 0) {
      if (!boundary) boundary = std::make_unique<Foam::meshSearch>(mesh_);
      const auto& tree = boundary->boundaryTree();
      const Foam::pointIndexHit hit = tree.findNearest(x, Foam::sqr(particles_.r[i]));
      if (hit.hit()) {
        found = mesh_.faceOwner()[tree.shapes().faceLabels()[hit.index()]];
        ++report.near_boundary;
      }
    }
    cell_[i] = found;
    if (found >= 0)
      now[tag] = found;
    else
      ++report.outside;
  }
  last_cell_.swap(now);
  if (report.near_boundary > 0)
    Foam::Info << "pfcFluidFoam: " << report.near_boundary << " of " << n
               << " particles have their centre in no cell but within their radius of the mesh boundary at t = "
               << mesh_.time().value() << " s (inside the body or beyond a wall); they are given to the cell of the "
               << "nearest boundary face" << Foam::endl;
  report.particles = n;
  report.seconds_locate += seconds_since(t0);
}

void ParticleCoupling::update_void_fraction(Foam::volScalarField& voidfraction, CouplingReport& report) {
  locate(report);
  const std::size_t n = particles_.size();
  offset_.assign(n + 1, 0);
  weights_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    if (cell_[i] >= 0) {
      void_fraction_->distribute(particles_.x[i], particles_.r[i], cell_[i], weights_);
      report.particle_volume += volume_of(particles_.r[i]);
    }
    offset_[i + 1] = weights_.size();
  }
  limit_solid_fraction(report);

  const auto& V = mesh_.V();
  Foam::scalarField solid(mesh_.nCells(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double vp = volume_of(particles_.r[i]);
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k) solid[weights_[k].cell] += weights_[k].weight * vp;
  }
  auto& eps = voidfraction.primitiveFieldRef();
  for (Foam::label c = 0; c < mesh_.nCells(); ++c) {
    const double s = solid[c] / V[c];
    eps[c] = 1.0 - s;
    report.deposited_volume += solid[c];
    report.max_solid_fraction = std::max(report.max_solid_fraction, s);
  }
  voidfraction.correctBoundaryConditions();
}

// The paper caps the solid fraction at 0.64 and gives the excess to the
// neighbour cells. Done here on each particle's weights, so the volume and the
// momentum of every particle stay whole; what moved is reported. Each pass
// works from the solid fractions at its start: every overfull cell keeps the
// share `keep` of what each particle has in it and gives the rest to the
// nearest cells with room (breadth first over the cell neighbours, one layer
// at a time, by the room each has; overfull cells claim room in turn, so no
// cell is filled past the cap). That map is the same for every particle, so
// the cells' new solid volume follows from the cells alone, and only the
// particles with weight in an overfull cell are touched. Reaching the room a
// few cells away in one pass matters next to a body held short of a wall,
// where the cells are squeezed thin and every neighbour is full.
void ParticleCoupling::limit_solid_fraction(CouplingReport& report) {
  const std::size_t n = particles_.size();
  const auto& V = mesh_.V();
  const Foam::label cells = mesh_.nCells();
  Foam::scalarField solid(cells, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double vp = volume_of(particles_.r[i]);
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k) solid[weights_[k].cell] += weights_[k].weight * vp;
  }
  auto overfull = [&](Foam::label c) { return solid[c] > solid_fraction_max_ * V[c] * (1 + 1e-12); };
  bool any = false;
  for (Foam::label c = 0; c < cells && !any; ++c) any = overfull(c);
  if (!any) return;

  std::vector<std::vector<CellWeight>> rows(n);
  for (std::size_t i = 0; i < n; ++i) rows[i].assign(weights_.begin() + offset_[i], weights_.begin() + offset_[i + 1]);
  std::vector<int> slot(static_cast<std::size_t>(cells), -1);  // index in `over` of an overfull cell
  std::vector<int> seen(static_cast<std::size_t>(cells), -1);  // the search (overfull cell) that visited a cell
  int search = 0;
  for (int pass = 0; pass < 50; ++pass) {
    struct Overfull {
      Foam::label cell;
      double keep;
      std::vector<CellWeight> shares;  // cell with room, share of what the cell gives
    };
    std::vector<Overfull> over;
    // The room each cell has left, as the overfull cells claim it in turn.
    Foam::scalarField next(solid);
    for (Foam::label c = 0; c < cells; ++c) {
      if (!overfull(c)) continue;
      const double excess = solid[c] - solid_fraction_max_ * V[c];
      Overfull o{c, 1.0, {}};
      std::vector<Foam::label> layer{c};
      double total = 0;  // the room found so far; o.shares holds it per cell until normalised
      ++search;
      seen[static_cast<std::size_t>(c)] = search;
      while (total < excess && !layer.empty()) {
        std::vector<Foam::label> outer;
        for (const Foam::label l : layer)
          for (const Foam::label nb : mesh_.cellCells()[l]) {
            if (seen[static_cast<std::size_t>(nb)] == search) continue;
            seen[static_cast<std::size_t>(nb)] = search;
            outer.push_back(nb);
            const double r = solid_fraction_max_ * V[nb] - next[nb];
            if (r > 0) {
              o.shares.push_back({nb, r});
              total += r;
            }
          }
        layer.swap(outer);
      }
      if (total <= 0) continue;  // no room anywhere: the whole mesh is at the cap
      const double given = std::min(excess, total);
      o.keep = (solid[c] - given) / solid[c];
      for (auto& sh : o.shares) {
        sh.weight /= total;
        next[sh.cell] += given * sh.weight;
      }
      next[c] -= given;
      slot[static_cast<std::size_t>(c)] = static_cast<int>(over.size());
      over.push_back(std::move(o));
    }
    if (over.empty()) break;
    for (std::size_t i = 0; i < n; ++i) {
      std::vector<CellWeight>& row = rows[i];
      const bool touched = std::any_of(row.begin(), row.end(), [&](const CellWeight& cw) {
        return slot[static_cast<std::size_t>(cw.cell)] >= 0;
      });
      if (!touched) continue;
      const double vp = volume_of(particles_.r[i]);
      std::vector<CellWeight> add;
      for (auto& cw : row) {
        const int o = slot[static_cast<std::size_t>(cw.cell)];
        if (o < 0) continue;
        const double excess = cw.weight * (1 - over[static_cast<std::size_t>(o)].keep);
        cw.weight -= excess;
        report.moved_volume += excess * vp;
        for (const auto& sh : over[static_cast<std::size_t>(o)].shares) add.push_back({sh.cell, excess * sh.weight});
      }
      std::unordered_map<Foam::label, std::size_t> index;
      index.reserve(row.size() + add.size());
      for (std::size_t k = 0; k < row.size(); ++k) index.emplace(row[k].cell, k);
      for (const auto& a : add) {
        const auto it = index.find(a.cell);
        if (it != index.end()) {
          row[it->second].weight += a.weight;
        } else {
          index.emplace(a.cell, row.size());
          row.push_back(a);
        }
      }
    }
    for (const auto& o : over) slot[static_cast<std::size_t>(o.cell)] = -1;
    solid.transfer(next);
  }
  weights_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    weights_.insert(weights_.end(), rows[i].begin(), rows[i].end());
    offset_[i + 1] = weights_.size();
  }
}

void ParticleCoupling::update_drag(const Foam::volVectorField& U, const Foam::volScalarField& voidfraction,
                                   Foam::volScalarField& Kcell, Foam::volVectorField& KvCell) {
  const std::size_t n = particles_.size();
  const auto& V = mesh_.V();
  auto& K = Kcell.primitiveFieldRef();
  auto& Kv = KvCell.primitiveFieldRef();
  K = 0;
  Kv = Foam::Zero;
  ksl_.assign(n, 0.0);
  correction_.assign(linear_interpolation_ ? n : 0, Foam::Zero);
  Foam::tmp<Foam::volTensorField> gradU;
  if (linear_interpolation_) gradU = Foam::fvc::grad(U);
  const auto& centres = mesh_.C();
  for (std::size_t i = 0; i < n; ++i) {
    if (offset_[i] == offset_[i + 1]) continue;  // outside the mesh
    double eps = 0;
    Foam::vector u = Foam::Zero;
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      eps += weights_[k].weight * voidfraction[weights_[k].cell];
      u += weights_[k].weight * U[weights_[k].cell];
    }
    if (linear_interpolation_) {
      // Eq. 12 in the particle's cell; the difference to the weighted cell value is
      // kept so that the force and the fluid's source use the same velocity.
      const Foam::label c = cell_[i];
      const Foam::vector u_linear = U[c] + ((particles_.x[i] - centres[c]) & gradU()[c]);
      correction_[i] = u_linear - u;
      u = u_linear;
    }
    models::DragInput in;
    in.eps = std::min(std::max(eps, 1.0 - solid_fraction_max_), 1.0);
    in.d_p = 2 * particles_.r[i];
    in.rho_f = rho_f_;
    in.mu_f = mu_f_;
    in.slip = Foam::mag(u - particles_.v[i]);
    ksl_[i] = drag_law_->ksl(in);
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      const Foam::label c = weights_[k].cell;
      const double a = weights_[k].weight * ksl_[i] / (rho_f_ * V[c]);
      K[c] += a;
      // S/rho = K U - Kv = sum w Ksl (U + correction - v) / (rho V): the drag the
      // particle gets, with its interpolated velocity, is what the fluid loses.
      Kv[c] += a * (linear_interpolation_ ? particles_.v[i] - correction_[i] : particles_.v[i]);
    }
  }
  Kcell.correctBoundaryConditions();
  KvCell.correctBoundaryConditions();
}

void ParticleCoupling::compute_forces(const Foam::volVectorField& U, const Foam::volVectorField& gradp,
                                      const Foam::volScalarField& Kcell, const Foam::volVectorField& KvCell,
                                      std::vector<double>& forces, std::vector<double>* implicit,
                                      CouplingReport& report) {
  const auto t0 = Clock::now();
  const std::size_t n = particles_.size();
  Foam::tmp<Foam::volTensorField> gradGradp;
  if (linear_interpolation_) gradGradp = Foam::fvc::grad(gradp);
  const auto& centres = mesh_.C();
  forces.assign(ParticleForces::width * n, 0.0);
  if (implicit) implicit->assign(ParticleDragImplicit::width * n, 0.0);
  Foam::vector drag_sum = Foam::Zero;
  double magnitude_sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (offset_[i] == offset_[i + 1]) continue;
    Foam::vector u = Foam::Zero, gp = Foam::Zero;
    for (std::size_t k = offset_[i]; k < offset_[i + 1]; ++k) {
      u += weights_[k].weight * U[weights_[k].cell];
      gp += weights_[k].weight * gradp[weights_[k].cell];
    }
    if (linear_interpolation_) {
      // Eqs. 12-13: the velocity as in update_drag (the cell values of this step plus
      // the interpolation's offset from them), the pressure gradient from its cell.
      const Foam::label c = cell_[i];
      u += correction_[i];
      gp = gradp[c] + ((particles_.x[i] - centres[c]) & gradGradp()[c]);
    }
    const Foam::vector drag = ksl_[i] * (u - particles_.v[i]);
    const Foam::vector pressure = -volume_of(particles_.r[i]) * rho_f_ * gp;  // eq. 7, with buoyancy
    drag_sum += drag;
    magnitude_sum += Foam::mag(drag);
    const Foam::vector f = implicit ? pressure : drag + pressure;
    double* force = forces.data() + ParticleForces::width * i;
    for (int d = 0; d < 3; ++d) force[ParticleForces::fx + d] = f[d];
    if (implicit) {
      double* row = implicit->data() + ParticleDragImplicit::width * i;
      row[ParticleDragImplicit::ksl] = ksl_[i];
      for (int d = 0; d < 3; ++d) row[ParticleDragImplicit::ufx + d] = u[d];
    }
  }
  // The momentum the fluid received: minus the integral of S_p = rho (Kcell U - KvCell).
  Foam::vector source = Foam::Zero;
  const auto& V = mesh_.V();
  for (Foam::label c = 0; c < mesh_.nCells(); ++c)
    source -= rho_f_ * V[c] * (Kcell[c] * U[c] - KvCell[c]);
  report.drag_sum = drag_sum;
  report.fluid_source_sum = source;
  const double scale = std::max({Foam::mag(drag_sum), magnitude_sum, 1e-300});
  report.newton_relative_error = Foam::mag(drag_sum + source) / scale;
  report.seconds_forces += seconds_since(t0);
}

}  // namespace pfc::fluid
