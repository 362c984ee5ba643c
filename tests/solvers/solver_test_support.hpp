#pragma once
// Helpers of the solver tests: copy a case to a temporary folder, edit its
// files, run it with `pfc run`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace pfc::test {

namespace fs = std::filesystem;

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Replaces the first match of `pattern` in file `p` by `replacement`; fails the test if absent.
inline void edit(const fs::path& p, const std::string& pattern, const std::string& replacement) {
  std::string text = read_file(p);
  const std::regex re(pattern);
  ASSERT_TRUE(std::regex_search(text, re)) << pattern << " not in " << p;
  text = std::regex_replace(text, re, replacement, std::regex_constants::format_first_only);
  std::ofstream(p) << text;
}

// A fresh copy of cases/<name> in the temporary folder, without run output.
// An empty temporary folder for a copy of cases/<name>, one per test (`tag`) and process.
inline fs::path fresh_case_dir(const std::string& name, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-" + name + "-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

// A failed test keeps its run folder (and says where) for a look; a passed one removes it.
inline void keep_if_failed(const fs::path& dir, bool failed, const std::string& label) {
  if (failed)
    std::printf("[%s] the run is kept in %s\n", label.c_str(), dir.c_str());
  else
    fs::remove_all(dir);
}

inline fs::path copy_case(const std::string& name, const std::string& tag) {
  const fs::path dir = fresh_case_dir(name, tag);
  fs::copy(fs::path(PFC_SOURCE_DIR) / "cases" / name, dir, fs::copy_options::recursive);
  fs::remove_all(dir / "run");
  return dir;
}

// The input files of cases/<name> only, in the temporary folder: the top-level
// files given, dem/in.liggghts, fluid/0, fluid/system and fluid/constant's
// dictionaries; no output of earlier runs in the source folder (time folders,
// the mesh, logs, the long variants' fluid_* copies).
inline fs::path copy_case_inputs(const std::string& name, const std::string& tag,
                                 std::initializer_list<const char*> top_files) {
  const fs::path src = fs::path(PFC_SOURCE_DIR) / "cases" / name;
  const fs::path dir = fresh_case_dir(name, tag);
  fs::create_directories(dir / "dem");
  fs::create_directories(dir / "fluid" / "constant");
  for (const char* f : top_files) fs::copy_file(src / f, dir / f);
  fs::copy_file(src / "dem" / "in.liggghts", dir / "dem" / "in.liggghts");
  fs::copy(src / "fluid" / "0", dir / "fluid" / "0", fs::copy_options::recursive);
  fs::copy(src / "fluid" / "system", dir / "fluid" / "system", fs::copy_options::recursive);
  for (const char* f : {"couplingProperties", "g", "transportProperties"})
    fs::copy_file(src / "fluid" / "constant" / f, dir / "fluid" / "constant" / f);
  return dir;
}

// The number captured by the first group of `pattern` in a check's output;
// a failure of the test (and NaN) when the output does not have it.
inline double number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) {
    ADD_FAILURE() << "'" << pattern << "' not in the check's output:\n" << text;
    return NAN;
  }
  return std::stod(m[1].str());
}

// A table of numbers read from a run's output, its columns found by the names of
// its header line. Reading throws std::runtime_error naming the file when it is
// missing, has no header, or holds a row that is not a full row of numbers: an
// output that is not there must fail the test, not read as zeros.
struct Table {
  fs::path file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;

  std::size_t index(const std::string& name) const {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return i;
    std::string all;
    for (const auto& n : names) all += " " + n;
    throw std::runtime_error(file.string() + ": no column '" + name + "' (columns:" + all + ")");
  }
  std::vector<double> column(const std::string& name) const {
    const std::size_t c = index(name);
    std::vector<double> v;
    for (const auto& r : rows) v.push_back(r[c]);
    return v;
  }
};

// Edits a copy of the settling_sphere case into two particles of which the
// fluid removes one: the DEM box reaches 10 mm above the fluid mesh, particle 1
// settles inside the mesh, particle 2 starts 8 mm above its top;
// outsideParticles remove sends its tag (particle_removals) and pfc-liggghts
// --remove-outside deletes it. The run ends at t = 0.01 s.
inline void make_one_of_two_particles_removed_outside(const fs::path& dir) {
  edit(dir / "dem/in.liggghts", R"(block 0 0.01 0 0.05 0 0.01)", "block 0 0.01 0 0.06 0 0.01");
  edit(dir / "dem/in.liggghts", R"(create_atoms\s+1 single 0.005 0.04 0.005 units box)",
       "create_atoms 1 single 0.005 0.04 0.005 units box\ncreate_atoms 1 single 0.005 0.058 0.005 units box");
  edit(dir / "dem/in.liggghts", R"(set\s+atom 1 diameter)", "set atom * diameter");
  edit(dir / "fluid/constant/couplingProperties", R"(outsideParticles\s+\w+;)", "outsideParticles remove;");
  edit(dir / "case.yaml", R"(end: [0-9.eE+-]+)", "end: 0.01");
  edit(dir / "case.yaml", R"(offers: \[particle_forces\])", "offers: [particle_forces, particle_removals]");
  edit(dir / "case.yaml", R"(needs: \[particle_forces\])", "needs: [particle_forces, particle_removals]");
  edit(dir / "case.yaml", R"(args: \[--script, in.liggghts\])", "args: [--script, in.liggghts, --remove-outside]");
}

namespace detail {
inline double parse_number(const std::string& text, const fs::path& file, std::size_t line) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": '" + text + "' is not a number");
  return v;
}

inline std::ifstream open_output(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + " does not exist or cannot be read: the run wrote no such output");
  return in;
}
}  // namespace detail

// A comma separated file whose first line names the columns (monitors.csv).
inline Table read_csv(const fs::path& file) {
  Table t;
  t.file = file;
  auto in = detail::open_output(file);
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw std::runtime_error(file.string() + ": no header line");
  std::stringstream header(line);
  for (std::string c; std::getline(header, c, ',');) t.names.push_back(c);
  for (std::size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) row.push_back(detail::parse_number(c, file, n));
    if (row.size() != t.names.size())
      throw std::runtime_error(file.string() + ":" + std::to_string(n) + ": " + std::to_string(row.size()) +
                               " values, the header names " + std::to_string(t.names.size()));
    t.rows.push_back(std::move(row));
  }
  return t;
}

// A file of LIGGGHTS' `fix print ... title "# name[unit] name[unit] ..."`: blank
// separated numbers under a title line that names each column, a unit in
// brackets after the name (the unit may hold blanks: "p_z[kg m/s]").
inline Table read_print_file(const fs::path& file) {
  Table t;
  t.file = file;
  auto in = detail::open_output(file);
  std::string line;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (!t.names.empty()) continue;  // a later comment
      const std::regex name(R"(([^\s\[#]+)(\[[^\]]*\])?)");
      for (auto it = std::sregex_iterator(line.begin(), line.end(), name); it != std::sregex_iterator(); ++it)
        t.names.push_back((*it)[1].str());
      continue;
    }
    if (t.names.empty())
      throw std::runtime_error(file.string() + ": no title line naming the columns before line " + std::to_string(n));
    std::vector<double> row;
    std::istringstream ss(line);
    for (std::string c; ss >> c;) row.push_back(detail::parse_number(c, file, n));
    if (row.size() != t.names.size())
      throw std::runtime_error(file.string() + ":" + std::to_string(n) + ": " + std::to_string(row.size()) +
                               " values, the title names " + std::to_string(t.names.size()));
    t.rows.push_back(std::move(row));
  }
  if (t.names.empty()) throw std::runtime_error(file.string() + ": no title line naming the columns");
  return t;
}

struct PfcRun {
  int exit_code = -1;
  std::string output;  // stdout + stderr of pfc run
};

inline PfcRun run_pfc(const fs::path& case_file) {
  const fs::path out = case_file.parent_path() / "pfc.out";
  const std::string cmd =
      std::string(PFC_BIN_DIR) + "/pfc run --no-progress " + case_file.string() + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out)};
}

// A case's `check` script in folder `dir` with arguments `args` (e.g. a case
// file name); its report (stdout + stderr) is printed into the test's output.
inline PfcRun run_check(const fs::path& dir, const std::string& args = "") {
  const fs::path out = dir / "check.out";
  const std::string cmd = "/usr/bin/python3 " + (dir / "check").string() + " " + args + " > " + out.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  PfcRun check{WIFEXITED(status) ? WEXITSTATUS(status) : -1, read_file(out)};
  std::printf("%s", check.output.c_str());
  return check;
}

}  // namespace pfc::test
