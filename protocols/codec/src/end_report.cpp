#include "pfc/protocol/end_report.hpp"

#include <nlohmann/json.hpp>

#include "pfc/protocol/codec.hpp"

namespace pfc::protocol {

std::string encode_end_report(const EndReport& report) {
  if (report.empty()) return {};
  nlohmann::json j;
  j["counters"] = nlohmann::json::array();
  for (const auto& [name, value] : report.counters) j["counters"].push_back({name, value});
  j["notes"] = report.notes;
  j["warnings"] = report.warnings;
  return j.dump();
}

EndReport decode_end_report(const std::string& text) {
  EndReport report;
  if (text.empty()) return report;
  try {
    const auto j = nlohmann::json::parse(text);
    if (!j.is_object()) throw DecodeError("the bye's end report is not a JSON object: " + text);
    if (j.contains("counters"))
      for (const auto& c : j.at("counters"))
        report.counters.emplace_back(c.at(0).get<std::string>(), c.at(1).get<double>());
    if (j.contains("notes")) report.notes = j.at("notes").get<std::vector<std::string>>();
    if (j.contains("warnings")) report.warnings = j.at("warnings").get<std::vector<std::string>>();
  } catch (const nlohmann::json::exception& e) {
    throw DecodeError(std::string("the bye's end report is malformed: ") + e.what());
  }
  return report;
}

}  // namespace pfc::protocol
