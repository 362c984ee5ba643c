#pragma once
// One LIGGGHTS (LAMMPS) instance driven through its library interface:
// the user's input script, `run N pre no post no` per coupling window, and the
// per-particle data exchange of library_cfd_coupling.h (data_liggghts_to_of /
// data_of_to_liggghts) that `fix couple/cfd ... mpi` provides.
//
// LIGGGHTS ends the process on an error in the script or a run: with exit(1)
// (Error::all, after writing "ERROR: ..." to its screen and log) or MPI_Abort
// (Error::one, after writing "ERROR on proc 0: ..." to its screen only). Its
// screen is therefore a line-buffered file that error_report() reads back.
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace pfc::dem {

// Per-tag array in the layout LIGGGHTS' CFD data exchange expects: one row per
// particle tag 1..max_tag (row t-1 for tag t), `width` doubles each, in one
// contiguous block reached through a table of row pointers (a double**).
// LIGGGHTS reduces the whole block at once (MPI_Allreduce over len1*len2).
class TagArray {
 public:
  explicit TagArray(int width) : width_(width) { resize(0); }
  void resize(int max_tag);  // zero filled; keeps at least one row so the table is never empty
  int max_tag() const { return max_tag_; }
  int width() const { return width_; }
  double* row(int tag) { return data_.data() + static_cast<std::size_t>(tag - 1) * width_; }
  const double* row(int tag) const { return data_.data() + static_cast<std::size_t>(tag - 1) * width_; }
  void* table() { return rows_.data(); }  // double**, as LIGGGHTS takes it

 private:
  int width_;
  int max_tag_ = 0;
  std::vector<double> data_;
  std::vector<double*> rows_;
};

struct LiggghtsOptions {
  std::string script;       // input script, read with input->file()
  std::string log_file;     // LIGGGHTS log (-log)
  std::string screen_file;  // LIGGGHTS screen output, line buffered; "-": this program's stdout
};

class Liggghts {
 public:
  // Creates LIGGGHTS on MPI_COMM_SELF (serial; MPI must be initialised), runs
  // the script, then `run 0` so that the coupling fixes are initialised (they
  // register the exchanged properties in init()).
  explicit Liggghts(const LiggghtsOptions& options);
  ~Liggghts();
  Liggghts(const Liggghts&) = delete;
  Liggghts& operator=(const Liggghts&) = delete;

  double timestep() const;   // update->dt [s]
  long long step() const;    // update->ntimestep
  double time() const;       // simulated time [s]
  long long natoms() const;  // atom->natoms (not current right after atoms were lost)
  int max_tag() const;       // largest particle tag in use (0 without particles)

  // The simulation box (domain->boxlo/boxhi) [m] and which of x, y, z are periodic.
  struct Box {
    std::array<double, 3> lo{}, hi{};
    std::array<bool, 3> periodic{};
  };
  Box box() const;

  // `run steps pre no post no`. The first half step of a run uses the forces of
  // the last step before it (pre no keeps them): the fluid force applied between
  // two runs acts from the second half step on.
  void run(long long steps);

  // data_liggghts_to_of: fills `out` (resized to max_tag()) with `name` of every
  // particle by tag; rows of unused tags are 0.
  void gather(const char* name, const char* type, TagArray& out);
  // data_of_to_liggghts: sets `name` of every particle by tag from `in`, which must
  // have max_tag() rows.
  void scatter(const char* name, const char* type, TagArray& in);
  // Fills `out` (resized to max_tag()) with each particle's density [kg/m3] by
  // tag, from LIGGGHTS' per-atom density (atom_style granular), or mass / volume
  // for styles with a per-atom mass only. Serial LIGGGHTS: all atoms are local.
  void gather_density(TagArray& out);

  // Deletes the particles with these tags (`group ... id` + `delete_atoms group
  // ... compress no`: the other particles keep their tags). Unknown tags are skipped.
  void delete_particles(const std::vector<int>& tags);

  // One input line, as if in the script (LIGGGHTS stops the process on an error).
  void command(const std::string& line);
  // The LAMMPS_NS::LAMMPS instance, for the parts of pfc-liggghts that reach
  // into LIGGGHTS' classes (body_wall_mesh.cpp).
  void* instance() const { return lmp_; }

 private:
  LiggghtsOptions options_;
  void* lmp_ = nullptr;  // LAMMPS_NS::LAMMPS*
};

// What LIGGGHTS wrote about its last error: the last "ERROR" line of its screen
// file (with the few message lines just before it) or else of its log; "" if none.
std::string error_report(const std::string& screen_file, const std::string& log_file);

}  // namespace pfc::dem
