// bench-liggghts-alone: the baseline of benchmarks/bench_fluidized_bed. LIGGGHTS
// (libliggghts only: no pfc library, no coupler, no other process) runs a script
// the way pfc-liggghts does, window by window, and at the start of every window
// puts the forces of a recorded coupled run into the same coupling fix property
// pfc-liggghts uses (`dragforce` of fix couple/cfd/force, by tag, through
// data_of_to_liggghts), then runs the window's DEM steps (`run N pre no post no`).
// Its time per window is what the DEM costs without pfc.
//
// Usage: bench-liggghts-alone --script in.liggghts --forces forces.bin --steps 100
//          [--log log.liggghts] [--screen screen.liggghts] [--final-state state.bin]
// forces.bin (little-endian, written by bench_fluidized_bed from the trace):
//   char[8] "PFCFRC01"; int64 windows; int64 max_tag;
//   per window: int64 has_forces (0: leave the property as it is, as pfc-liggghts does
//   before the fluid's first answer); double[max_tag][3] force of tag 1..max_tag.
// final-state.bin: char[8] "PFCXV001"; int64 max_tag; double[max_tag][6] x, v by tag.
// Prints one line: `bench-liggghts-alone: windows W steps S seconds_loop L seconds_liggghts R seconds_forces F`.
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

// LIGGGHTS 3.8 (Debian libliggghts-dev), used unmodified.
#include <input.h>
#include <lammps.h>
#include <library_cfd_coupling.h>
#include <universe.h>

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct Options {
  std::string script, forces, log = "log.liggghts", screen = "screen.liggghts", final_state;
  long long steps = 0;
};

[[noreturn]] void usage(const std::string& problem) {
  std::fprintf(stderr,
               "bench-liggghts-alone: %s\nusage: bench-liggghts-alone --script FILE --forces FILE --steps N [--log "
               "FILE] [--screen FILE] [--final-state FILE]\n",
               problem.c_str());
  std::exit(2);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) usage("missing value after " + a);
    const std::string v = argv[++i];
    if (a == "--script")
      o.script = v;
    else if (a == "--forces")
      o.forces = v;
    else if (a == "--steps")
      o.steps = std::atoll(v.c_str());
    else if (a == "--log")
      o.log = v;
    else if (a == "--screen")
      o.screen = v;
    else if (a == "--final-state")
      o.final_state = v;
    else
      usage("unknown argument " + a);
  }
  if (o.script.empty() || o.forces.empty() || o.steps <= 0) usage("--script, --forces and --steps N > 0 are required");
  return o;
}

// The recorded forces, all windows in memory, so that reading them costs nothing
// inside the timed loop.
struct RecordedForces {
  std::int64_t windows = 0, max_tag = 0;
  std::vector<std::int64_t> has_forces;
  std::vector<double> values;  // [windows][max_tag][3]
  const double* window(std::int64_t k) const { return values.data() + static_cast<std::size_t>(k * max_tag * 3); }
};

RecordedForces read_forces(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot open the forces file " + path);
  char magic[8];
  RecordedForces r;
  bool ok = std::fread(magic, 1, 8, f) == 8 && std::memcmp(magic, "PFCFRC01", 8) == 0 &&
            std::fread(&r.windows, 8, 1, f) == 1 && std::fread(&r.max_tag, 8, 1, f) == 1 && r.windows >= 0 &&
            r.max_tag >= 0;
  if (ok) {
    r.has_forces.resize(r.windows);
    r.values.resize(static_cast<std::size_t>(r.windows * r.max_tag * 3));
    const std::size_t per_window = static_cast<std::size_t>(r.max_tag * 3);
    for (std::int64_t k = 0; k < r.windows && ok; ++k)
      ok = std::fread(&r.has_forces[k], 8, 1, f) == 1 &&
           std::fread(r.values.data() + k * per_window, 8, per_window, f) == per_window;
  }
  std::fclose(f);
  if (!ok)
    throw std::runtime_error("the forces file " + path + " is not a PFCFRC01 file written by bench_fluidized_bed");
  return r;
}

// Per-tag array as LIGGGHTS' CFD data exchange takes it: a table of row pointers.
struct TagTable {
  TagTable(std::int64_t rows, int width) : data(static_cast<std::size_t>(rows * width)), table(rows) {
    for (std::int64_t i = 0; i < rows; ++i) table[i] = data.data() + i * width;
  }
  std::vector<double> data;
  std::vector<double*> table;
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  MPI_Init(nullptr, nullptr);
  try {
    const RecordedForces forces = read_forces(o.forces);
    // As pfc-liggghts' LIGGGHTS session: never `-screen none` (LIGGGHTS 3.8 crashes
    // writing to a null screen), a line-buffered screen file, the script, `run 0`.
    std::vector<std::string> args{"liggghts", "-screen", "/dev/null", "-log", o.log};
    std::vector<char*> argv_l;
    for (auto& a : args) argv_l.push_back(a.data());
    argv_l.push_back(nullptr);
    auto* lmp = new LAMMPS_NS::LAMMPS(static_cast<int>(args.size()), argv_l.data(), MPI_COMM_SELF);
    std::FILE* screen = std::fopen(o.screen.c_str(), "w");
    if (!screen) throw std::runtime_error("cannot write the screen file " + o.screen);
    std::setvbuf(screen, nullptr, _IOLBF, 0);
    if (lmp->screen) std::fclose(lmp->screen);
    lmp->screen = screen;
    lmp->universe->uscreen = screen;
    lmp->input->file(o.script.c_str());
    lmp->input->one("run 0 post no");

    const int max_tag = liggghts_get_maxtag(lmp);
    if (max_tag != forces.max_tag)
      throw std::runtime_error("the script has particle tags up to " + std::to_string(max_tag) +
                               ", the forces file up to " + std::to_string(forces.max_tag) +
                               ": record the forces with this script");
    TagTable force(max_tag, 3);
    const std::string run = "run " + std::to_string(o.steps) + " pre no post no";
    double seconds_liggghts = 0, seconds_forces = 0;
    const auto loop = Clock::now();
    for (std::int64_t k = 0; k < forces.windows; ++k) {
      auto t0 = Clock::now();
      if (forces.has_forces[k]) {
        std::memcpy(force.data.data(), forces.window(k), force.data.size() * sizeof(double));
        data_of_to_liggghts("dragforce", "vector-atom", lmp, force.table.data(), "double");
      }
      seconds_forces += seconds_since(t0);
      t0 = Clock::now();
      lmp->input->one(run.c_str());
      seconds_liggghts += seconds_since(t0);
    }
    const double seconds_loop = seconds_since(loop);
    std::printf(
        "bench-liggghts-alone: windows %lld steps %lld seconds_loop %.6f seconds_liggghts %.6f seconds_forces %.6f\n",
        static_cast<long long>(forces.windows), static_cast<long long>(forces.windows * o.steps), seconds_loop,
        seconds_liggghts, seconds_forces);

    if (!o.final_state.empty()) {
      TagTable x(max_tag, 3), v(max_tag, 3);
      void* xt = x.table.data();
      void* vt = v.table.data();
      data_liggghts_to_of("x", "vector-atom", lmp, xt, "double");
      data_liggghts_to_of("v", "vector-atom", lmp, vt, "double");
      std::FILE* f = std::fopen(o.final_state.c_str(), "wb");
      if (!f) throw std::runtime_error("cannot write " + o.final_state);
      const std::int64_t n = max_tag;
      std::fwrite("PFCXV001", 1, 8, f);
      std::fwrite(&n, 8, 1, f);
      for (int t = 0; t < max_tag; ++t) {
        std::fwrite(x.table[t], 8, 3, f);
        std::fwrite(v.table[t], 8, 3, f);
      }
      std::fclose(f);
    }
    delete lmp;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench-liggghts-alone: %s\n", e.what());
    MPI_Finalize();
    return 1;
  }
  MPI_Finalize();
  return 0;
}
