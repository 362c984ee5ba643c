// The drag-law registry: laws chosen by name at run time, as OpenFOAM's
// run-time selection and LAMMPS styles do.
#include <sstream>

#include "pfc/core/user_error.hpp"
#include "pfc/models/drag_law.hpp"

namespace pfc::models {

// Built-in laws, one file each in laws/. Listed here explicitly: self-registering
// statics in a static library are dropped by the linker when nothing references
// their object file. A new law adds its file, one line here and one test.
DragLawInfo stokes_drag_law();
DragLawInfo schiller_naumann_drag_law();
DragLawInfo di_felice_drag_law();
DragLawInfo ergun_wen_yu_drag_law();
DragLawInfo beetstra_drag_law();
DragLawInfo koch_hill_drag_law();

namespace {

std::string joined_names(const std::vector<DragLawInfo>& laws) {
  std::ostringstream os;
  for (std::size_t i = 0; i < laws.size(); ++i) os << (i ? ", " : "") << laws[i].name;
  return os.str();
}

void check_new(const std::vector<DragLawInfo>& laws, const DragLawInfo& info) {
  if (info.name.empty()) throw UserError("register_drag_law: the drag law has no name");
  if (!info.make) throw UserError("register_drag_law: drag law '" + info.name + "' has no factory");
  for (const auto& law : laws)
    if (law.name == info.name)
      throw UserError("register_drag_law: a drag law named '" + info.name +
                      "' exists already; known drag laws: " + joined_names(laws));
}

std::vector<DragLawInfo>& registry() {
  static std::vector<DragLawInfo> laws = [] {
    std::vector<DragLawInfo> built_in;
    for (auto info : {stokes_drag_law(), schiller_naumann_drag_law(), di_felice_drag_law(), ergun_wen_yu_drag_law(),
                      beetstra_drag_law(), koch_hill_drag_law()}) {
      check_new(built_in, info);
      built_in.push_back(std::move(info));
    }
    return built_in;
  }();
  return laws;
}

}  // namespace

std::unique_ptr<DragLaw> make_drag_law(const std::string& name) {
  for (const auto& law : registry())
    if (law.name == name) return law.make();
  throw UserError("unknown drag law '" + name + "'; known drag laws: " + joined_names(registry()) +
                  " (docs/drag-laws.md)");
}

std::vector<std::string> drag_law_names() {
  std::vector<std::string> names;
  for (const auto& law : registry()) names.push_back(law.name);
  return names;
}

const std::vector<DragLawInfo>& drag_laws() { return registry(); }

void register_drag_law(DragLawInfo info) {
  check_new(registry(), info);
  registry().push_back(std::move(info));
}

}  // namespace pfc::models
