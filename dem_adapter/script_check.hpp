#pragma once
// Checks a user's LIGGGHTS input script for the commands pfc-liggghts relies on,
// by reading its text, before any LAMMPS object exists (LIGGGHTS itself would
// stop the process with exit() on a missing piece, or silently exchange nothing).
//
// Required (docs/dem-adapter.md):
//   atom_modify map array                      particles are found by tag
//   fix ID group couple/cfd couple_every N mpi the library data exchange
//   fix ID group couple/cfd/force              --coupling explicit
//   fix ID group couple/cfd/force/implicit     --coupling implicit
//
// Commands must appear literally in the script or in a file it includes with a
// literal `include FILE`; commands built from variables are not seen.
#include <string>
#include <vector>

namespace pfc::dem {

enum class Coupling { explicit_forces, implicit_drag };

struct ScriptCommand {
  std::string file;                // script or included file, as given
  int line = 0;                    // first line of the command (continuations joined)
  std::vector<std::string> words;  // comment stripped, split at blanks
  std::string text() const;        // the words joined by single blanks
};

// Reads the script (and literal includes, relative to the current folder, as
// LIGGGHTS does) into commands. Throws pfc::UserError if a file cannot be read.
std::vector<ScriptCommand> read_script(const std::string& path);

struct ScriptCheckOptions {
  Coupling coupling = Coupling::explicit_forces;
  int substeps = 0;  // DEM steps per window, when known (for the suggested couple_every)
};

// The body's wall mesh that --body-mesh NAME names: `fix NAME group
// mesh/surface/stress file X.stl ... reference_point X Y Z`, and a `fix ...
// wall/gran ... meshes ... NAME ...` that lets the particles touch it.
struct BodyMeshCommand {
  std::string where;  // file:line
  std::string text;   // the command
  std::string stl;    // the value of its `file` keyword
};
// Throws pfc::UserError naming the script, what is missing and the line to
// write: no such fix, another style, no reference_point, no wall/gran using it.
BodyMeshCommand find_body_mesh(const std::string& path, const std::string& name);

// Throws pfc::UserError listing every problem, one line each, naming the script,
// what is missing or wrong and the exact line to add or change.
void check_script(const std::string& path, const ScriptCheckOptions& options);

}  // namespace pfc::dem
