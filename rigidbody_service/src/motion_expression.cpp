#include "pfc/rigidbody/motion_expression.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <muParser.h>

#include <vector>

#include "pfc/core/user_error.hpp"

namespace pfc::rigidbody {

struct MotionExpression::Parser {
  mu::Parser parser;
  mutable double t = 0;  // the variable the expression reads
};

MotionExpression::MotionExpression(const std::string& text, const std::string& key)
    : parser_(std::make_unique<Parser>()), text_(text) {
  try {
    parser_->parser.DefineVar("t", &parser_->t);
    parser_->parser.SetExpr(text);
    // GetUsedVar lists every variable of the expression, defined or not.
    std::vector<std::string> unknown;
    for (const auto& [name, ptr] : parser_->parser.GetUsedVar())
      if (name != "t") unknown.push_back(name);
    if (!unknown.empty())
      throw UserError(fmt::format(
          "{}: unknown variable '{}' in the expression '{}': the only variable of a prescribed motion is the time "
          "t [s] (functions: sin, cos, exp, sqrt, ...; constant _pi)",
          key, fmt::join(unknown, "', '"), text));
    parser_->parser.Eval();
  } catch (const mu::Parser::exception_type& e) {
    throw UserError(fmt::format("{}: the expression '{}' does not parse: {} (write a formula of t, e.g. 0.1 - 0.05*t)",
                                key, text, e.GetMsg()));
  }
}

MotionExpression::~MotionExpression() = default;
MotionExpression::MotionExpression(MotionExpression&&) noexcept = default;
MotionExpression& MotionExpression::operator=(MotionExpression&&) noexcept = default;

double MotionExpression::value(double t) const {
  parser_->t = t;
  return parser_->parser.Eval();
}

double MotionExpression::derivative(double t) const {
  // muParser's Diff: a fourth-order central difference around t.
  return parser_->parser.Diff(&parser_->t, t);
}

}  // namespace pfc::rigidbody
