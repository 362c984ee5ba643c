#include "liggghts_session.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

// LIGGGHTS 3.8 (Debian libliggghts-dev), used unmodified.
#include <atom.h>
#include <domain.h>
#include <input.h>
#include <lammps.h>
#include <library_cfd_coupling.h>
#include <universe.h>
#include <update.h>

#include "pfc/core/assert.hpp"
#include "pfc/core/user_error.hpp"

namespace pfc::dem {
namespace {
LAMMPS_NS::LAMMPS* as_lammps(void* p) { return static_cast<LAMMPS_NS::LAMMPS*>(p); }
}  // namespace

void TagArray::resize(int max_tag) {
  max_tag_ = max_tag;
  const int rows = std::max(max_tag, 1);
  data_.assign(static_cast<std::size_t>(rows) * width_, 0.0);
  rows_.resize(rows);
  for (int i = 0; i < rows; ++i) rows_[i] = data_.data() + static_cast<std::size_t>(i) * width_;
}

Liggghts::Liggghts(const LiggghtsOptions& options) : options_(options) {
  // Never `-screen none`: LIGGGHTS 3.8 then writes to a null FILE (Region::reset_random
  // during fix insert/pack) and crashes. /dev/null first, then our own FILE.
  std::vector<std::string> args{"liggghts", "-screen", "/dev/null", "-log", options_.log_file};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  auto* lmp = new LAMMPS_NS::LAMMPS(static_cast<int>(args.size()), argv.data(), MPI_COMM_SELF);
  lmp_ = lmp;
  // The screen, line buffered so that an error message written just before an
  // MPI_Abort is not lost in a buffer. LIGGGHTS closes it at the end.
  std::FILE* out =
      options_.screen_file == "-" ? ::fdopen(::dup(STDOUT_FILENO), "w") : std::fopen(options_.screen_file.c_str(), "w");
  if (!out) {
    delete lmp;
    lmp_ = nullptr;
    throw UserError(fmt::format("cannot open the LIGGGHTS screen file '{}' for writing: {}; give another --screen",
                                options_.screen_file, std::strerror(errno)));
  }
  std::setvbuf(out, nullptr, _IOLBF, 0);
  if (lmp->screen) std::fclose(lmp->screen);
  lmp->screen = out;
  lmp->universe->uscreen = out;
  lmp->input->file(options_.script.c_str());
  // Initialises every fix (the coupling fixes register their exchanged
  // properties in init()) without advancing; later runs skip the setup.
  lmp->input->one("run 0 post no");
}

Liggghts::~Liggghts() { delete as_lammps(lmp_); }

double Liggghts::timestep() const { return as_lammps(lmp_)->update->dt; }
long long Liggghts::step() const { return static_cast<long long>(as_lammps(lmp_)->update->ntimestep); }
double Liggghts::time() const { return as_lammps(lmp_)->update->get_cur_time(); }
long long Liggghts::natoms() const { return static_cast<long long>(as_lammps(lmp_)->atom->natoms); }
int Liggghts::max_tag() const { return liggghts_get_maxtag(lmp_); }

Liggghts::Box Liggghts::box() const {
  const auto* domain = as_lammps(lmp_)->domain;
  Box b;
  for (int d = 0; d < 3; ++d) {
    b.lo[d] = domain->boxlo[d];
    b.hi[d] = domain->boxhi[d];
    b.periodic[d] = domain->periodicity[d] != 0;
  }
  return b;
}

void Liggghts::gather_density(TagArray& out) {
  out.resize(max_tag());
  const auto* atom = as_lammps(lmp_)->atom;
  constexpr double kPi = 3.14159265358979323846;
  for (int i = 0; i < atom->nlocal; ++i) {
    const int tag = atom->tag[i];
    if (tag < 1 || tag > out.max_tag()) continue;
    double density = 0;
    if (atom->density_flag && atom->density)
      density = atom->density[i];
    else if (atom->rmass_flag && atom->rmass && atom->radius && atom->radius[i] > 0)
      density = atom->rmass[i] / (4.0 / 3.0 * kPi * atom->radius[i] * atom->radius[i] * atom->radius[i]);
    out.row(tag)[0] = density;
  }
}

void Liggghts::run(long long steps) {
  // The setup was done by `run 0` after the script: no neighbour list rebuild or
  // force recomputation here, and no statistics at the end.
  const std::string command = fmt::format("run {} pre no post no", steps);
  as_lammps(lmp_)->input->one(command.c_str());
}

void Liggghts::command(const std::string& line) { as_lammps(lmp_)->input->one(line.c_str()); }

void Liggghts::delete_particles(const std::vector<int>& tags) {
  if (tags.empty()) return;
  auto* lmp = as_lammps(lmp_);
  // LAMMPS input lines are limited in length: the ids go in groups of 200.
  constexpr std::size_t kIdsPerLine = 200;
  for (std::size_t first = 0; first < tags.size(); first += kIdsPerLine) {
    std::string line = "group pfc_removed id";
    for (std::size_t i = first; i < std::min(tags.size(), first + kIdsPerLine); ++i)
      line += fmt::format(" {}", tags[i]);
    lmp->input->one(line.c_str());
  }
  lmp->input->one("delete_atoms group pfc_removed compress no");
  lmp->input->one("group pfc_removed delete");
}

void Liggghts::gather(const char* name, const char* type, TagArray& out) {
  out.resize(max_tag());
  void* table = out.table();
  data_liggghts_to_of(name, type, lmp_, table, "double");
}

void Liggghts::scatter(const char* name, const char* type, TagArray& in) {
  PFC_ASSERT(in.max_tag() == max_tag(), "scatter of {}: array for {} tags, LIGGGHTS has {}", name, in.max_tag(),
             max_tag());
  data_of_to_liggghts(name, type, lmp_, in.table(), "double");
}

namespace {
std::vector<std::string> read_lines(const std::string& path) {
  std::vector<std::string> lines;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

bool starts_with(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

// A line LIGGGHTS prints as part of an error explanation (not thermo output).
bool is_message_line(const std::string& s) {
  return !s.empty() && !std::isspace(static_cast<unsigned char>(s[0])) &&
         !std::isdigit(static_cast<unsigned char>(s[0])) && !starts_with(s, "Loop time") &&
         !starts_with(s, "CFD Coupling established") && !starts_with(s, "Step") && !starts_with(s, "ERROR") &&
         !starts_with(s, "WARNING");
}
}  // namespace

std::string error_report(const std::string& screen_file, const std::string& log_file) {
  for (const std::string& file : {screen_file, log_file}) {
    if (file.empty() || file == "-" || file == "/dev/null") continue;
    const auto lines = read_lines(file);
    for (std::size_t i = lines.size(); i-- > 0;) {
      if (!starts_with(lines[i], "ERROR")) continue;
      std::size_t first = i;
      while (first > 0 && i - first < 3 && is_message_line(lines[first - 1])) --first;
      std::string report;
      for (std::size_t k = first; k <= i; ++k) report += (report.empty() ? "" : " / ") + lines[k];
      return report;
    }
  }
  return {};
}

}  // namespace pfc::dem
