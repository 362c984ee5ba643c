#include "pfc/coupler/end_reports.hpp"

#include <fmt/format.h>

#include <cstdio>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/end_report.hpp"

namespace pfc::coupler {

int print_end_reports(const CaseConfig& config, const RunSummary& summary) {
  int warnings = 0;
  for (std::size_t p = 0; p < summary.end_reports.size() && p < config.participants.size(); ++p) {
    const std::string& name = config.participants[p].name;
    protocol::EndReport report;
    try {
      report = protocol::decode_end_report(summary.end_reports[p]);
    } catch (const protocol::DecodeError& e) {
      std::printf("     %s: %s\n", name.c_str(), e.what());
      continue;
    }
    if (!report.counters.empty()) {
      std::string line;
      for (const auto& [counter, value] : report.counters)
        line += fmt::format("{}{} {:.6g}", line.empty() ? "" : ", ", counter, value);
      std::printf("     %s: %s\n", name.c_str(), line.c_str());
    }
    for (const auto& note : report.notes) std::printf("     %s: %s\n", name.c_str(), note.c_str());
    for (const auto& warning : report.warnings) std::printf("     %s: WARNING: %s\n", name.c_str(), warning.c_str());
    warnings += static_cast<int>(report.warnings.size());
  }
  if (warnings > 0)
    std::printf(
        "pfc: run '%s' went to its end, but with %d warning(s) from its participants (above): not a plain "
        "success (exit code %d)\n",
        config.name.c_str(), warnings, exit_code::kFinishedWithWarnings);
  std::fflush(stdout);
  return warnings;
}

}  // namespace pfc::coupler
