// The end report a participant's bye carries (protocol/end_report.hpp,
// protocols/README.md): what pfc run prints under its summary.
#include <gtest/gtest.h>

#include "pfc/protocol/codec.hpp"
#include "pfc/protocol/end_report.hpp"

using pfc::protocol::decode_end_report;
using pfc::protocol::encode_end_report;
using pfc::protocol::EndReport;

TEST(EndReport, RoundTripKeepsCountersInOrderNotesAndWarnings) {
  EndReport r;
  r.counters = {{"particles at the start", 2}, {"inserted", 0}, {"lost", 1}, {"largest speed", 0.163}};
  r.notes = {"a note"};
  r.warnings = {"1 particle lost"};
  const EndReport back = decode_end_report(encode_end_report(r));
  EXPECT_EQ(back.counters, r.counters);
  EXPECT_EQ(back.notes, r.notes);
  EXPECT_EQ(back.warnings, r.warnings);
}

TEST(EndReport, AnEmptyReportIsAByeWithoutPayload) {
  EXPECT_EQ(encode_end_report(EndReport{}), "");
  EXPECT_TRUE(decode_end_report("").empty());
}

TEST(EndReport, MalformedReportsAreDecodeErrors) {
  EXPECT_THROW(decode_end_report("[1, 2]"), pfc::protocol::DecodeError);
  EXPECT_THROW(decode_end_report("{\"counters\": [[\"lost\", \"one\"]]}"), pfc::protocol::DecodeError);
  EXPECT_THROW(decode_end_report("not json"), pfc::protocol::DecodeError);
}
