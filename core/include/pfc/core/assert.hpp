#pragma once
// Internal invariants: a failed PFC_ASSERT is a bug of ours, not a user error.
// It prints the condition, the place and a context message, then aborts so a
// core dump or debugger shows the state.
#include <fmt/format.h>

namespace pfc::detail {
[[noreturn]] void assertion_failed(const char* condition, const char* file, int line, const std::string& context);
}

#define PFC_ASSERT(cond, ...)                                                                          \
  do {                                                                                                 \
    if (!(cond)) ::pfc::detail::assertion_failed(#cond, __FILE__, __LINE__, fmt::format(__VA_ARGS__)); \
  } while (0)
