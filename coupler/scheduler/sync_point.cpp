#include "pfc/scheduler/sync_point.hpp"

#include <fmt/format.h>

namespace pfc::scheduler {

std::string describe(const CaseConfig& config, const std::vector<SyncPoint>& sync_points) {
  std::string out;
  auto name = [&](int p) { return config.participants.at(p).name; };
  for (const auto& sp : sync_points) {
    out += fmt::format("sync point {}  window [{:.6g}, {:.6g}) s\n", sp.index, sp.time, sp.time + config.window);
    int n = 0;
    for (const auto& step : sp.steps) {
      const auto& part = config.participants.at(step.participant);
      out += fmt::format("  {}. {} ({}) advances {} step{} of {:.6g} s\n", ++n, part.name, part.role, part.substeps,
                         part.substeps == 1 ? "" : "s", part.dt);
      for (const auto& in : step.inputs) {
        const auto& field = config.fields.at(in.field);
        if (in.produced_in < 0)
          out +=
              fmt::format("       reads  {:<18} none yet (its producer {} runs later)\n", field.name, field.producer);
        else
          out += fmt::format("       reads  {:<18} from {}, window {}\n", field.name, field.producer, in.produced_in);
      }
      for (const auto& d : step.outputs) {
        std::string to;
        for (int c : d.to) to += (to.empty() ? "" : ", ") + name(c);
        out +=
            fmt::format("       sends  {:<18} -> {}\n", config.fields.at(d.field).name, to.empty() ? "(nobody)" : to);
      }
    }
  }
  return out;
}

}  // namespace pfc::scheduler
