#pragma once
/// Parameter expressions of action chains: how a step's parameters are computed from the
/// request's target, the chain's parameters and the robot's current state.
///
/// A small arithmetic language over numbers and 3-vectors (robot frame, metres):
///   literals       0.05, -1e-3
///   variables      target, hand, approach_height, ...  (the scope decides which exist)
///   vectors        vec(x, y, z)
///   components     target.x, hand.z
///   operators      + - (numbers or vectors), * (number·number, number·vector), / (by a number),
///                  unary -, parentheses
///   functions      min(a, b), max(a, b), clamp(x, lo, hi), abs(x), sqrt(x), atan2(y, x),
///                  norm(v), unit(v), cos(x), sin(x)
/// Parse errors name the context and the position; evaluation errors (an unknown variable, a
/// vector where a number is needed) name the context and the expression.

#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"

namespace macsi::action {

/// A number or a 3-vector.
struct Value {
  bool is_vector = false;
  double number = 0;
  Vec3 vector = Vec3::Zero();

  static Value Number(double x) { return {false, x, Vec3::Zero()}; }
  static Value Vector(const Vec3& v) { return {true, 0, v}; }
};

/// Named values an expression is evaluated in.
using Scope = std::map<std::string, Value>;

class Expression {
 public:
  Expression() = default;
  /// Parses text; throws macsi::Error "context: expression 'text': message at column c".
  static Expression Parse(const std::string& text, const std::string& context);
  /// A constant.
  static Expression Constant(double x);

  /// Evaluates in a scope; throws macsi::Error on unknown variables or type errors.
  Value Evaluate(const Scope& scope) const;
  /// Evaluates and requires a number / a vector.
  double EvaluateNumber(const Scope& scope) const;
  Vec3 EvaluateVector(const Scope& scope) const;

  /// The variable names the expression reads.
  std::set<std::string> Variables() const;
  const std::string& text() const { return text_; }
  bool empty() const { return nodes_.empty(); }

  struct Node {
    enum class Kind { kNumber, kVariable, kUnaryMinus, kBinary, kCall, kComponent };
    Kind kind = Kind::kNumber;
    double number = 0;
    std::string name;  // variable, function or component (x|y|z)
    char op = 0;       // + - * /
    std::vector<int> args;
  };

 private:
  Value Eval(int node, const Scope& scope) const;
  std::string text_;
  std::string context_;
  std::vector<Node> nodes_;
  int root_ = -1;
};

}  // namespace macsi::action
