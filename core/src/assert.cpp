#include "pfc/core/assert.hpp"

#include <cstdio>
#include <cstdlib>

namespace pfc::detail {
void assertion_failed(const char* condition, const char* file, int line, const std::string& context) {
  std::fprintf(stderr, "pfc: internal error (a bug, please report it): %s:%d: assertion '%s' failed: %s\n", file, line,
               condition, context.c_str());
  std::fflush(stderr);
  std::abort();
}
}  // namespace pfc::detail
