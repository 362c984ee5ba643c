// The progress display's text: honest before the first window (who the
// coupler waits for, since when, no time left), a time left from the windows
// that ran after the first one only, and how often it prints off a terminal.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "pfc/coupler/progress_display.hpp"

namespace {

using pfc::coupler::Progress;
using pfc::coupler::ProgressDisplay;

// A FILE* whose text the test reads back.
class Captured {
 public:
  Captured() : file_(open_memstream(&buffer_, &size_)) {}
  ~Captured() {
    std::fclose(file_);
    std::free(buffer_);
  }
  std::FILE* file() { return file_; }
  std::string text() {
    std::fflush(file_);
    return std::string(buffer_, size_);
  }

 private:
  char* buffer_ = nullptr;
  std::size_t size_ = 0;
  std::FILE* file_;
};

Progress waiting_for(const std::string& name, double since, double now, std::uint64_t done = 0) {
  Progress p;
  p.windows_total = 250;
  p.windows_done = done;
  p.end_time = 0.25;
  p.time = 1e-3 * static_cast<double>(done);
  p.wall_seconds = now;
  p.waiting = true;
  p.waiting_for = name;
  p.waiting_since = since;
  return p;
}

Progress window_done(std::uint64_t done, double now, std::uint64_t bytes = 0) {
  Progress p = waiting_for("", 0, now, done);
  p.waiting = false;
  p.bytes_exchanged = bytes;
  return p;
}

std::size_t lines(const std::string& text) {
  std::size_t n = 0;
  for (char c : text) n += c == '\n';
  return n;
}

TEST(ProgressDisplay, BeforeTheFirstWindowItNamesWhoIsPreparingAndForHowLong) {
  Captured out;
  ProgressDisplay display(out.file(), true, false);
  // A DEM settling its bed: connected after 3 s, 20 min later still no window.
  display.update(waiting_for("dem", 3, 1209));
  const std::string text = out.text();
  EXPECT_NE(text.find("preparing"), std::string::npos) << text;
  EXPECT_NE(text.find("'dem'"), std::string::npos) << text;
  EXPECT_NE(text.find("waiting 20:06"), std::string::npos) << text;
  EXPECT_NE(text.find("elapsed 20:09"), std::string::npos) << text;
  EXPECT_NE(text.find("window 0/250"), std::string::npos) << text;
  EXPECT_EQ(text.find("left 0"), std::string::npos) << "no time left before windows run: " << text;
  EXPECT_EQ(text.find("windows/s"), std::string::npos) << text;
}

TEST(ProgressDisplay, WhileParticipantsConnectItSaysSo) {
  Captured out;
  ProgressDisplay display(out.file(), true, false);
  display.update(waiting_for("", 0, 4));
  EXPECT_NE(out.text().find("connecting: waiting 0:04 for every participant"), std::string::npos) << out.text();
}

TEST(ProgressDisplay, TheTimeLeftComesFromTheWindowsAfterTheFirst) {
  Captured out;
  ProgressDisplay display(out.file(), true, false);
  // The first window completes after 1200 s of preparation, then windows take 2 s each.
  display.update(window_done(1, 1200, 1000));
  const std::string first = out.text();
  EXPECT_NE(first.find("left: estimated from window 2 on"), std::string::npos) << first;
  EXPECT_EQ(first.find("windows/s"), std::string::npos) << first;
  for (std::uint64_t k = 2; k <= 25; ++k)  // window 25 is 10%: printed
    display.update(window_done(k, 1200 + 2.0 * double(k - 1), 1000 + 2000000 * (k - 1)));
  const std::string text = out.text();
  const std::string last = text.substr(text.rfind('[', text.size() - 2));
  // 24 windows in 48 s: 0.5 windows/s, 225 windows left: 450 s = 7:30. Counting
  // the preparation (25 windows in 1248 s) would have said 3:07:12.
  EXPECT_NE(last.find("window 25/250"), std::string::npos) << last;
  EXPECT_NE(last.find("0.5 windows/s"), std::string::npos) << last;
  EXPECT_NE(last.find("1.0 MB/s"), std::string::npos) << last;
  EXPECT_NE(last.find("left 7:30"), std::string::npos) << last;
}

TEST(ProgressDisplay, ALongWaitDuringTheRunNamesTheParticipant) {
  Captured out;
  ProgressDisplay display(out.file(), true, true);
  display.update(window_done(1, 10));
  display.update(window_done(2, 11));
  display.update(waiting_for("fluid", 11, 30, 2));
  const std::string text = out.text();
  EXPECT_NE(text.find("waiting 0:19 for 'fluid'"), std::string::npos) << text;
  EXPECT_NE(text.find("left 4:08"), std::string::npos) << text;  // 248 windows at 1 window/s
}

TEST(ProgressDisplay, OffATerminalAWaitPrintsAtMostOnceAMinute) {
  Captured out;
  ProgressDisplay display(out.file(), true, false);
  // The coupler reports every 20 ms while it waits: 130 s of waiting.
  for (int i = 0; i <= 6500; ++i) display.update(waiting_for("dem", 0, 0.02 * i));
  EXPECT_EQ(lines(out.text()), 3u) << out.text();  // at 0, 60 and 120 s
}

TEST(ProgressDisplay, OffATerminalWindowsPrintEveryTenPercentOrTenSeconds) {
  Captured out;
  ProgressDisplay display(out.file(), true, false);
  // 250 windows, 0.01 s each: one line per 10% (25 windows) and the last.
  for (std::uint64_t k = 1; k <= 250; ++k) display.update(window_done(k, 0.01 * double(k)));
  EXPECT_EQ(lines(out.text()), 11u) << out.text();
}

TEST(ProgressDisplay, OnATerminalOneLineIsRedrawn) {
  Captured out;
  ProgressDisplay display(out.file(), true, true);
  display.update(waiting_for("dem", 0, 1));
  display.update(window_done(1, 2));
  display.finish();
  const std::string text = out.text();
  EXPECT_EQ(text.front(), '\r');
  EXPECT_NE(text.find("\x1b[K\r["), std::string::npos) << "the second report redraws the line";
  EXPECT_EQ(lines(text), 1u) << "finish() ends the line";
}

TEST(ProgressDisplay, DisabledItPrintsNothing) {
  Captured out;
  ProgressDisplay display(out.file(), false, true);
  display.update(window_done(1, 2));
  display.finish();
  EXPECT_TRUE(out.text().empty());
}

}  // namespace
