// Parameter expressions of action chains.
#include <cmath>

#include <gtest/gtest.h>

#include "macsi/action/expression.h"
#include "macsi/common/error.h"

namespace macsi::action {
namespace {

Scope TestScope() {
  Scope s;
  s["target"] = Value::Vector(Vec3(0.3, -0.1, 0.05));
  s["gap"] = Value::Number(0.12);
  s["height"] = Value::Number(0.15);
  return s;
}

TEST(ExpressionTest, ArithmeticOverNumbersAndVectors) {
  const Scope s = TestScope();
  EXPECT_DOUBLE_EQ(Expression::Parse("1 + 2 * 3", "t").EvaluateNumber(s), 7);
  EXPECT_DOUBLE_EQ(Expression::Parse("(1 + 2) * 3", "t").EvaluateNumber(s), 9);
  EXPECT_DOUBLE_EQ(Expression::Parse("-gap / 2", "t").EvaluateNumber(s), -0.06);
  EXPECT_DOUBLE_EQ(Expression::Parse("1e-3 * 2", "t").EvaluateNumber(s), 0.002);
  const Vec3 start = Expression::Parse("vec(target.x, target.y - gap, max(target.z, 0.045))", "t").EvaluateVector(s);
  EXPECT_NEAR((start - Vec3(0.3, -0.22, 0.05)).norm(), 0, 1e-12);
  const Vec3 up = Expression::Parse("target + vec(0, 0, height) * 2", "t").EvaluateVector(s);
  EXPECT_NEAR(up.z(), 0.35, 1e-12);
  EXPECT_NEAR(Expression::Parse("norm(unit(target))", "t").EvaluateNumber(s), 1.0, 1e-12);
  EXPECT_NEAR(Expression::Parse("clamp(5, 0, 1) + abs(-2) + sqrt(4)", "t").EvaluateNumber(s), 5.0, 1e-12);
  EXPECT_NEAR(Expression::Parse("atan2(1, 1)", "t").EvaluateNumber(s), M_PI / 4, 1e-12);
  EXPECT_EQ(Expression::Parse("vec(target.x, gap, 1) - target", "t").Variables(),
            (std::set<std::string>{"target", "gap"}));
}

TEST(ExpressionTest, ParseErrorsNameTheContextAndColumn) {
  try {
    Expression::Parse("vec(1, 2", "chains.yaml: push.steps[1]: at");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("chains.yaml: push.steps[1]: at"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("column"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Expression::Parse("1 +", "t"), Error);
  EXPECT_THROW(Expression::Parse("foo(1)", "t"), Error);
  EXPECT_THROW(Expression::Parse("max(1)", "t"), Error);
  EXPECT_THROW(Expression::Parse("target.w", "t"), Error);
  EXPECT_THROW(Expression::Parse("1 2", "t"), Error);
}

TEST(ExpressionTest, EvaluationErrors) {
  const Scope s = TestScope();
  EXPECT_THROW(Expression::Parse("missing + 1", "t").Evaluate(s), Error);
  EXPECT_THROW(Expression::Parse("target + 1", "t").Evaluate(s), Error);
  EXPECT_THROW(Expression::Parse("target * target", "t").Evaluate(s), Error);
  EXPECT_THROW(Expression::Parse("1 / (gap - gap)", "t").Evaluate(s), Error);
  EXPECT_THROW(Expression::Parse("target", "t").EvaluateNumber(s), Error);
  EXPECT_THROW(Expression::Parse("gap", "t").EvaluateVector(s), Error);
  EXPECT_THROW(Expression::Parse("gap.x", "t").Evaluate(s), Error);
}

}  // namespace
}  // namespace macsi::action
