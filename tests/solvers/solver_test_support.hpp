#pragma once
// Helpers of the solver tests: copy a case to a temporary folder, edit its
// files, run it with `pfc run`.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <regex>
#include <string>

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
inline fs::path copy_case(const std::string& name, const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("pfc-" + name + "-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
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
  const fs::path dir = fs::temp_directory_path() / ("pfc-" + name + "-" + tag + "-" + std::to_string(::getpid()));
  fs::remove_all(dir);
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

}  // namespace pfc::test
