#pragma once
// A scalar function of time t given as text in the input file ("0.1 - 0.05*t",
// "0.2*sin(10*t)"), evaluated with muParser. Its time derivative is muParser's
// numerical one (a fourth-order central difference), so prescribed velocities
// follow the positions without a second expression.
#include <memory>
#include <string>

namespace pfc::rigidbody {

class MotionExpression {
 public:
  // Throws pfc::UserError naming `key` (file and key, e.g.
  // "body.yaml: constraint.position[2]") when the text does not parse or uses
  // a variable other than t.
  MotionExpression(const std::string& text, const std::string& key);
  ~MotionExpression();
  MotionExpression(MotionExpression&&) noexcept;
  MotionExpression& operator=(MotionExpression&&) noexcept;

  double value(double t) const;
  double derivative(double t) const;
  const std::string& text() const { return text_; }

 private:
  struct Parser;
  std::unique_ptr<Parser> parser_;
  std::string text_;
};

}  // namespace pfc::rigidbody
