#pragma once
// What the participants said about the run in their bye (protocol/end_report.hpp),
// for the end of `pfc run`'s summary: their counters and notes, and their
// warnings, which keep a run that finished from being reported as a plain success.
#include "pfc/core/case_config.hpp"
#include "pfc/core/exit_codes.hpp"
#include "pfc/coupler/coupler.hpp"

namespace pfc::coupler {

// Prints each participant's end report under the summary; returns the number of
// warnings (with any, pfc ends with exit_code::kFinishedWithWarnings). A
// malformed report is printed as such (the run itself is over).
int print_end_reports(const CaseConfig& config, const RunSummary& summary);

}  // namespace pfc::coupler
