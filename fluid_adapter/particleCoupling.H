#pragma once
// The fluid side of unresolved CFD-DEM (paper eqs. 7-11): the particles the DEM
// sent for this window are located in the mesh, their volume gives the void
// fraction, their drag coefficients give the implicit momentum source, and
// after the fluid step the hydrodynamic force on each particle is computed
// from the same weights, so that the force sent to the DEM is exactly minus
// the momentum the fluid received.
//
// Units: SI. OpenFOAM's p here is kinematic (p/rho_f, m2/s2); forces are in N.
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "fvCFD.H"
#include "voidfraction/voidFractionModel.H"

namespace pfc::models {
class DragLaw;
}

namespace pfc::fluid {

// Particles of one window, in the row order of the particle_state array.
struct ParticleSet {
  std::vector<double> tag;
  std::vector<Foam::vector> x, v;  // [m], [m/s]
  std::vector<double> r;           // [m]
  std::vector<double> density;     // [kg/m3]
  std::size_t size() const { return tag.size(); }
};

// What a window's coupling did, for the monitors and the log.
struct CouplingReport {
  std::size_t particles = 0;
  std::size_t outside = 0;            // centre in no cell, farther than its radius from the mesh boundary
  std::size_t near_boundary = 0;      // centre in no cell, within its radius of the boundary: in its nearest cell
  double particle_volume = 0;         // [m3] of located particles
  double deposited_volume = 0;        // [m3] sum over cells of (1 - eps) V: equals particle_volume
  double moved_volume = 0;            // [m3] moved to neighbours by the solid-fraction limit
  double max_solid_fraction = 0;
  Foam::vector drag_sum = Foam::Zero;         // [N] sum of drag forces sent to the DEM
  Foam::vector fluid_source_sum = Foam::Zero; // [N] integral of the momentum source given to the fluid
  double newton_relative_error = 0;   // |drag_sum + fluid_source_sum| / |drag_sum|
  double seconds_locate = 0, seconds_forces = 0;
};

class ParticleCoupling {
 public:
  ParticleCoupling(const Foam::fvMesh& mesh, const Foam::dictionary& properties, double rho_f, double nu_f);
  ~ParticleCoupling();

  // Reads a particle_state array [N, 9] (its columns: pfc/protocol/fields.hpp).
  void set_particles(const double* state, std::size_t n);
  const ParticleSet& particles() const { return particles_; }
  // Drag coefficient of each particle [N s/m] from the last update_drag (0 outside the mesh).
  const std::vector<double>& ksl() const { return ksl_; }

  // Locates the particles on the current (moved) mesh and fills the void
  // fraction. A particle whose centre lies in no cell but within its radius of
  // the mesh boundary (inside the body next to its surface, or just beyond a
  // wall) belongs to the cell of the nearest boundary face; one farther away
  // is outside (no void fraction, no force).
  void update_void_fraction(Foam::volScalarField& voidfraction, CouplingReport& report);

  // Drag coefficient of each particle from the current U, and the cell fields of
  // the semi-implicit source: Kcell = sum w Ksl / (rho V) [1/s] and
  // KvCell = sum w Ksl v / (rho V) [m/s2], so that S/rho = Kcell U - KvCell.
  void update_drag(const Foam::volVectorField& U, const Foam::volScalarField& voidfraction,
                   Foam::volScalarField& Kcell, Foam::volVectorField& KvCell);

  // Forces on the particles from the solved U and the solver's cell pressure
  // gradient gradp (kinematic; pEqn.H builds it from one consistent pressure per
  // face, so the pressure forces on fluid and particles add up to the boundary
  // pressures), written as [N, 3] rows: drag + pressure gradient (explicit
  // coupling), or only the pressure gradient with Ksl and uf in `implicit` [N, 4]
  // (implicit coupling).
  void compute_forces(const Foam::volVectorField& U, const Foam::volVectorField& gradp, const Foam::volScalarField& Kcell,
                      const Foam::volVectorField& KvCell, std::vector<double>& forces, std::vector<double>* implicit,
                      CouplingReport& report);

  // Tags of this window's particles whose centre lies in no cell (for
  // outsideParticles remove: the DEM deletes them), in row order.
  std::vector<double> outside_tags() const;

  const std::string& drag_law_name() const { return drag_law_name_; }
  const std::string& void_fraction_model_name() const { return void_fraction_name_; }

 private:
  void locate(CouplingReport& report);
  void limit_solid_fraction(CouplingReport& report);

  const Foam::fvMesh& mesh_;
  double rho_f_, mu_f_;
  double solid_fraction_max_;
  std::string drag_law_name_, void_fraction_name_;
  std::unique_ptr<models::DragLaw> drag_law_;
  std::unique_ptr<VoidFractionModel> void_fraction_;

  ParticleSet particles_;
  std::vector<Foam::label> cell_;                        // per particle, -1 outside
  std::unordered_map<long long, Foam::label> last_cell_;  // tag -> cell of the previous window
  // Weights of each particle over cells, compressed rows: particle i owns
  // entries [offset_[i], offset_[i+1]).
  std::vector<std::size_t> offset_;
  std::vector<CellWeight> weights_;
  std::vector<double> ksl_;  // [N s/m] per particle
  // interpolation linear (eqs. 12-13): per particle, the linearly interpolated fluid
  // velocity minus the weighted cell velocity, from the U of update_drag [m/s].
  bool linear_interpolation_ = false;
  std::vector<Foam::vector> correction_;
};

}  // namespace pfc::fluid
