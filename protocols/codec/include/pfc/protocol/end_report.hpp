#pragma once
// Payload of a participant's bye (JSON text, element type u8; protocols/README.md):
// what it has to say about the run as a whole, which `pfc run` prints in its
// summary. Counters (e.g. the DEM's particles inserted, removed on request and
// lost), notes (printed) and warnings: a run whose participants reported a
// warning is not reported as a plain success (pfc's exit code says so).
#include <string>
#include <utility>
#include <vector>

namespace pfc::protocol {

struct EndReport {
  std::vector<std::pair<std::string, double>> counters;  // in the order to print them
  std::vector<std::string> notes;
  std::vector<std::string> warnings;
  bool empty() const { return counters.empty() && notes.empty() && warnings.empty(); }
};

// {"counters": [[name, value], ...], "notes": [...], "warnings": [...]}; "" for an empty report.
std::string encode_end_report(const EndReport& report);
// "" gives an empty report (a bye without payload). Throws DecodeError on anything else
// that is not such an object.
EndReport decode_end_report(const std::string& text);

}  // namespace pfc::protocol
