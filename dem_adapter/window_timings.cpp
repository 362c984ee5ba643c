#include "window_timings.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstring>

#include "pfc/core/user_error.hpp"

namespace pfc::dem {
namespace {
double clock_seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
}  // namespace

WindowTimingsFile::WindowTimingsFile(const std::string& path) {
  if (path.empty()) return;
  file_ = std::fopen(path.c_str(), "w");
  if (!file_)
    throw UserError(fmt::format("cannot write the timings file '{}': {}; give another --timings (or --timings none)",
                                path, std::strerror(errno)));
  std::fprintf(file_,
               "window,time,particles,dem_steps,clock_window_start,clock_window_end,seconds_liggghts,seconds_adapter,"
               "seconds_client_wait,seconds_client_send\n");
}

WindowTimingsFile::~WindowTimingsFile() {
  if (file_) std::fclose(file_);
}

void WindowTimingsFile::write(const WindowTimings& t) {
  if (!file_) return;
  // Buffered, not flushed per row: a row costs about a microsecond. The file is
  // complete when the program ends (also after a LIGGGHTS error: exit() flushes).
  std::fprintf(file_, "%llu,%.9g,%zu,%lld,%.9f,%.9f,%.6e,%.6e,%.6e,%.6e\n", static_cast<unsigned long long>(t.window),
               t.time, t.particles, t.dem_steps, clock_seconds(t.started), clock_seconds(t.finished),
               t.seconds_liggghts, t.seconds_adapter, t.seconds_client_wait, t.seconds_client_send);
}

}  // namespace pfc::dem
