#include "script_check.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>

#include "pfc/core/user_error.hpp"

namespace pfc::dem {
namespace {

// Splits one command at blanks; '#' outside quotes starts a comment. Quotes
// group words as in LIGGGHTS ("..." or '...'); they are kept out of the words.
std::vector<std::string> split_words(const std::string& text) {
  std::vector<std::string> words;
  std::string word;
  bool in_word = false;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote)
        quote = 0;
      else
        word += c;
      continue;
    }
    if (c == '#') break;
    if (c == '"' || c == '\'') {
      quote = c;
      in_word = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
      if (in_word) words.push_back(word);
      word.clear();
      in_word = false;
      continue;
    }
    word += c;
    in_word = true;
  }
  if (in_word) words.push_back(word);
  return words;
}

void read_into(const std::string& path, int depth, std::vector<ScriptCommand>& out, std::set<std::string>& open_files) {
  std::ifstream in(path);
  if (!in) {
    std::error_code ec;
    const auto absolute = std::filesystem::absolute(path, ec);
    throw UserError(
        fmt::format("LIGGGHTS script '{}' (= '{}') cannot be read: {}; check --script in the "
                    "participant's args (relative paths start at its working directory)",
                    path, absolute.string(), std::strerror(errno)));
  }
  open_files.insert(path);
  std::string line, command;
  int number = 0, first = 0;
  while (std::getline(in, line)) {
    ++number;
    if (command.empty()) first = number;
    // A trailing '&' (before any comment) continues the command on the next line.
    std::string body = line;
    while (!body.empty() && (body.back() == ' ' || body.back() == '\t' || body.back() == '\r')) body.pop_back();
    if (!body.empty() && body.back() == '&') {
      body.pop_back();
      command += body + " ";
      continue;
    }
    command += line;
    ScriptCommand c{path, first, split_words(command)};
    command.clear();
    if (c.words.empty()) continue;
    // A literal include is followed; one built from variables cannot be.
    if (c.words[0] == "include" && c.words.size() >= 2 && c.words[1].find('$') == std::string::npos && depth < 16 &&
        !open_files.count(c.words[1]) && std::filesystem::is_regular_file(c.words[1])) {
      out.push_back(c);
      read_into(c.words[1], depth + 1, out, open_files);
      continue;
    }
    out.push_back(std::move(c));
  }
  if (!command.empty()) {
    ScriptCommand c{path, first, split_words(command)};
    if (!c.words.empty()) out.push_back(std::move(c));
  }
  open_files.erase(path);
}

bool is_fix(const ScriptCommand& c, const std::string& style) {
  return c.words.size() >= 4 && c.words[0] == "fix" && c.words[3] == style;
}

std::string where(const ScriptCommand& c) { return fmt::format("{}:{}", c.file, c.line); }

// A fix ID not used yet in the script, for the lines we suggest.
std::string free_fix_id(const std::vector<ScriptCommand>& commands, const std::vector<std::string>& candidates) {
  std::set<std::string> used;
  for (const auto& c : commands)
    if (c.words.size() >= 2 && c.words[0] == "fix") used.insert(c.words[1]);
  for (const auto& id : candidates)
    if (!used.count(id)) return id;
  std::string id = candidates.back();
  while (used.count(id)) id += "_";
  return id;
}

}  // namespace

std::string ScriptCommand::text() const {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : " ") + w;
  return s;
}

std::vector<ScriptCommand> read_script(const std::string& path) {
  std::vector<ScriptCommand> out;
  std::set<std::string> open_files;
  read_into(path, 0, out, open_files);
  return out;
}

void check_script(const std::string& path, const ScriptCheckOptions& options) {
  const auto commands = read_script(path);
  std::vector<std::string> problems;

  // Where the suggested lines go: atom_modify before the box exists, the fixes after it.
  const ScriptCommand* box = nullptr;
  for (const auto& c : commands)
    if (c.words[0] == "create_box" || c.words[0] == "read_data" || c.words[0] == "read_restart") {
      box = &c;
      break;
    }
  const std::string before_box = box ? fmt::format("before line {} (`{}`)", box->line, box->text())
                                     : std::string("before the box is defined (create_box, read_data or read_restart)");

  // 1. atom_modify map array: particles are found by tag (atom->map).
  const ScriptCommand* map_array = nullptr;
  const ScriptCommand* other_map = nullptr;
  for (const auto& c : commands) {
    if (c.words[0] != "atom_modify") continue;
    for (std::size_t i = 1; i + 1 < c.words.size(); ++i)
      if (c.words[i] == "map") (c.words[i + 1] == "array" ? map_array : other_map) = &c;
  }
  if (!map_array) {
    if (other_map)
      problems.push_back(fmt::format(
          "{}: `{}` selects another atom map: change it to `atom_modify map array`; pfc-liggghts gathers and applies "
          "particle data by tag, which needs LIGGGHTS' array map",
          where(*other_map), other_map->text()));
    else
      problems.push_back(fmt::format(
          "{}: `atom_modify map array` is missing: add the line `atom_modify map array` {}; pfc-liggghts gathers and "
          "applies particle data by tag, which needs LIGGGHTS' array map",
          path, before_box));
  }

  // 2. fix couple/cfd ... mpi: the library data exchange pfc-liggghts drives.
  std::vector<const ScriptCommand*> couple;
  for (const auto& c : commands)
    if (is_fix(c, "couple/cfd")) couple.push_back(&c);
  const std::string couple_id = couple.empty() ? free_fix_id(commands, {"cfd", "pfc_cfd"}) : couple.front()->words[1];
  const int every = options.substeps > 0 ? options.substeps : 100;
  const std::string couple_line = fmt::format("fix {} all couple/cfd couple_every {} mpi", couple_id, every);
  if (couple.empty()) {
    const std::string after_box =
        box ? fmt::format("after line {} (`{}`)", box->line, box->text()) : std::string("after the box is defined");
    problems.push_back(fmt::format(
        "{}: no `fix ... couple/cfd couple_every N mpi` is present: add the line `{}` {}, before any run; it opens "
        "LIGGGHTS' CFD data exchange, which pfc-liggghts drives through the library",
        path, couple_line, after_box));
  } else {
    const ScriptCommand& c = *couple.front();
    const bool every_ok = c.words.size() >= 6 && (c.words[4] == "couple_every" || c.words[4] == "every");
    const bool mpi_ok = c.words.size() >= 7 && c.words[6] == "mpi";
    if (!every_ok || !mpi_ok)
      problems.push_back(fmt::format(
          "{}: `{}` must exchange through the library: change it to `{}`; pfc-liggghts calls LIGGGHTS' data exchange "
          "(data_liggghts_to_of / data_of_to_liggghts), which needs `couple_every N mpi`",
          where(c), c.text(), fmt::format("fix {} {} couple/cfd couple_every {} mpi", c.words[1], c.words[2], every)));
    for (std::size_t i = 1; i < couple.size(); ++i)
      problems.push_back(
          fmt::format("{}: a second `fix ... couple/cfd` (`{}`; the first is at {}): remove it; "
                      "LIGGGHTS allows one",
                      where(*couple[i]), couple[i]->text(), where(c)));
  }

  // 3. The force fix for the coupling mode.
  const ScriptCommand* explicit_fix = nullptr;
  const ScriptCommand* implicit_fix = nullptr;
  for (const auto& c : commands) {
    if ((is_fix(c, "couple/cfd/force") || is_fix(c, "couple/cfd/dragforce")) && !explicit_fix) explicit_fix = &c;
    if (is_fix(c, "couple/cfd/force/implicit") && !implicit_fix) implicit_fix = &c;
  }
  const std::string after_couple =
      couple.empty() ? std::string("after it")
                     : fmt::format("after line {} (`{}`)", couple.front()->line, couple.front()->text());
  const std::string force_id = free_fix_id(commands, {"cfd_force", "pfc_cfd_force"});
  if (explicit_fix && implicit_fix) {
    const ScriptCommand& unwanted = options.coupling == Coupling::explicit_forces ? *implicit_fix : *explicit_fix;
    problems.push_back(fmt::format(
        "{}: `{}` and `{}` ({}) are both present: remove the line `{}`; with --coupling {} only `{}` may apply the "
        "fluid's force (both would add it twice)",
        where(unwanted), unwanted.text(), (&unwanted == implicit_fix ? explicit_fix : implicit_fix)->text(),
        where(&unwanted == implicit_fix ? *explicit_fix : *implicit_fix), unwanted.text(),
        options.coupling == Coupling::explicit_forces ? "explicit" : "implicit",
        options.coupling == Coupling::explicit_forces ? "couple/cfd/force" : "couple/cfd/force/implicit"));
  } else if (options.coupling == Coupling::explicit_forces && !explicit_fix) {
    if (implicit_fix)
      problems.push_back(fmt::format(
          "{}: `{}` applies implicit drag, but the participant runs with --coupling explicit: pass `--coupling "
          "implicit` in the participant's args in the case file (the fluid then sends particle_drag_implicit), or "
          "replace the line with `fix {} {} couple/cfd/force`",
          where(*implicit_fix), implicit_fix->text(), implicit_fix->words[1], implicit_fix->words[2]));
    else
      problems.push_back(fmt::format(
          "{}: no `fix ... couple/cfd/force` is present (needed by --coupling explicit): add the line `fix {} all "
          "couple/cfd/force` {}; it adds the hydrodynamic force received from the fluid (particle_forces) to the "
          "particles at every DEM step",
          path, force_id, after_couple));
  } else if (options.coupling == Coupling::implicit_drag && !implicit_fix) {
    if (explicit_fix)
      problems.push_back(fmt::format(
          "{}: `{}` applies explicit forces only, but the participant runs with --coupling implicit: replace the line "
          "with `fix {} {} couple/cfd/force/implicit`, or pass `--coupling explicit` in the participant's args in the "
          "case file",
          where(*explicit_fix), explicit_fix->text(), explicit_fix->words[1], explicit_fix->words[2]));
    else
      problems.push_back(fmt::format(
          "{}: no `fix ... couple/cfd/force/implicit` is present (needed by --coupling implicit): add the line `fix {} "
          "all couple/cfd/force/implicit` {}; it applies the drag Ksl (uf - v) received from the fluid "
          "(particle_drag_implicit) at every DEM step, plus the explicit rest (particle_forces)",
          path, force_id, after_couple));
  }

  if (problems.empty()) return;
  std::string message = fmt::format("the LIGGGHTS script {} cannot be coupled as it is ({} problem{}):", path,
                                    problems.size(), problems.size() == 1 ? "" : "s");
  for (const auto& p : problems) message += "\n  " + p;
  throw UserError(message);
}

BodyMeshCommand find_body_mesh(const std::string& path, const std::string& name) {
  const auto commands = read_script(path);
  const std::string example = fmt::format(
      "`fix {} all mesh/surface/stress file body.stl type 1 reference_point X Y Z` (X Y Z: the body's centre of "
      "mass at the start)",
      name);
  const ScriptCommand* fix = nullptr;
  std::vector<std::string> meshes;
  for (const auto& c : commands) {
    if (c.words.size() < 4 || c.words[0] != "fix") continue;
    if (c.words[1] == name) fix = &c;  // the last definition is the one that counts
    if (c.words[3].rfind("mesh/surface", 0) == 0) meshes.push_back(c.words[1]);
  }
  const std::string others = meshes.empty() ? std::string("it has no mesh fix")
                                            : fmt::format("its mesh fixes are {}", fmt::join(meshes, ", "));
  if (!fix)
    throw UserError(fmt::format(
        "the LIGGGHTS script {} has no fix `{}`, the body's wall mesh that --body-mesh {} names ({}): add {} and a "
        "`fix ... wall/gran ... mesh n_meshes 1 meshes {}` for the particles' contacts with it, or name another "
        "mesh with --body-mesh in the participant's args in the case file",
        path, name, name, others, example, name));
  if (fix->words[3] != "mesh/surface/stress")
    throw UserError(fmt::format(
        "{}: `{}` is a {} fix, but the body's wall mesh (--body-mesh {}) must be a mesh/surface/stress (it sums the "
        "particles' force and torque on the mesh): change the line to {}",
        where(*fix), fix->text(), fix->words[3], name, example));
  BodyMeshCommand out{where(*fix), fix->text(), {}};
  bool reference_point = false;
  for (std::size_t i = 4; i < fix->words.size(); ++i) {
    if (fix->words[i] == "file" && i + 1 < fix->words.size()) out.stl = fix->words[i + 1];
    if (fix->words[i] == "reference_point" && i + 3 < fix->words.size()) reference_point = true;
  }
  if (!reference_point)
    throw UserError(fmt::format(
        "{}: `{}` has no reference_point: add `reference_point X Y Z` with the body's centre of mass at the start; "
        "LIGGGHTS takes the torque on the mesh about it and pfc-liggghts moves the body about it",
        where(*fix), fix->text()));
  bool touched = false;
  for (const auto& c : commands) {
    if (c.words.size() < 4 || c.words[0] != "fix" || c.words[3] != "wall/gran") continue;
    const auto meshes_at = std::find(c.words.begin(), c.words.end(), "meshes");
    if (meshes_at != c.words.end() && std::find(meshes_at, c.words.end(), name) != c.words.end()) touched = true;
  }
  if (!touched)
    throw UserError(fmt::format(
        "the LIGGGHTS script {} has no `fix ... wall/gran` with the mesh `{}` ({}): the particles would pass "
        "through the body. Add, after that line, `fix {}_wall all wall/gran model hertz tangential history mesh "
        "n_meshes 1 meshes {}` (the contact model of your particles)",
        path, name, out.where, name, name));
  return out;
}

}  // namespace pfc::dem
