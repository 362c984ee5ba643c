#include "voidFractionModel.H"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pfc/core/user_error.hpp"

namespace pfc::fluid {

std::unique_ptr<VoidFractionModel> make_centre_void_fraction(const Foam::fvMesh&, const Foam::dictionary&);
std::unique_ptr<VoidFractionModel> make_divided_void_fraction(const Foam::fvMesh&, const Foam::dictionary&);
std::unique_ptr<VoidFractionModel> make_gaussian_void_fraction(const Foam::fvMesh&, const Foam::dictionary&);

namespace {
struct Entry {
  const char* name;
  std::unique_ptr<VoidFractionModel> (*make)(const Foam::fvMesh&, const Foam::dictionary&);
};
// The registry: a new model is one file plus one line here.
const Entry kModels[] = {
    {"centre", &make_centre_void_fraction},
    {"divided", &make_divided_void_fraction},
    {"gaussian", &make_gaussian_void_fraction},
};
}  // namespace

std::vector<std::string> void_fraction_model_names() {
  std::vector<std::string> names;
  for (const auto& e : kModels) names.push_back(e.name);
  return names;
}

std::unique_ptr<VoidFractionModel> make_void_fraction_model(const std::string& name, const Foam::fvMesh& mesh,
                                                            const Foam::dictionary& dict) {
  for (const auto& e : kModels)
    if (name == e.name) return e.make(mesh, dict);
  throw UserError(fmt::format("{}: voidFractionModel '{}' is unknown; known models: {}", dict.name().c_str(), name,
                              fmt::join(void_fraction_model_names(), ", ")));
}

}  // namespace pfc::fluid
