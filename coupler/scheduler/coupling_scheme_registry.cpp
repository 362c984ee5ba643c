#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pfc/core/user_error.hpp"
#include "pfc/scheduler/coupling_scheme.hpp"

namespace pfc::scheduler {

std::unique_ptr<CouplingScheme> make_serial_staggered(const CaseConfig& config);

namespace {
const std::vector<CouplingSchemeFactory>& registry() {
  static const std::vector<CouplingSchemeFactory> schemes{
      {"serial_staggered", "participants advance one after another within each window (Gauss-Seidel)",
       &make_serial_staggered},
  };
  return schemes;
}
}  // namespace

std::vector<std::string> coupling_scheme_names() {
  std::vector<std::string> names;
  for (const auto& s : registry()) names.push_back(s.name);
  return names;
}

std::unique_ptr<CouplingScheme> make_coupling_scheme(const CaseConfig& config) {
  for (const auto& s : registry())
    if (s.name == config.scheme.type) return s.make(config);
  throw UserError(fmt::format("{}: scheme.type: unknown coupling scheme '{}'; known schemes: {}", config.path,
                              config.scheme.type, fmt::join(coupling_scheme_names(), ", ")));
}

}  // namespace pfc::scheduler
