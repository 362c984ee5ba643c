#pragma once
// The two kinds of failure:
//  - UserError: the user can fix it (bad case file, bad input, a peer that does
//    not answer). Its message names the file, key, participant or sync point and
//    says what to do. Programs print it alone, without a stack of context.
//  - PFC_ASSERT: an internal invariant of ours broke; it stops with context.
#include <stdexcept>
#include <string>

namespace pfc {

class UserError : public std::runtime_error {
 public:
  explicit UserError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace pfc
