#include "macsi/curiosity/competence.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "macsi/common/error.h"

namespace macsi::curiosity {
namespace {

RankedLabel R(const std::string& label, double p, int n) { return {label, p, n}; }

TEST(CompetenceTest, BothResultsAreTheTarget) {
  // b_g = b1 = b2: n1 p1 + c1 = 5 * 0.8 - 1
  CompetenceResult r = Competence(R("cubes", 0.8, 5), R("cubes", 0.6, 5), "cubes");
  EXPECT_DOUBLE_EQ(r.value, 3.0);
  EXPECT_EQ(r.branch, CompetenceCase::kBothTarget);
}

TEST(CompetenceTest, FirstResultIsTheTarget) {
  // b_g = b1 != b2: n1 p1 / (1 + p2) + c1 = 5 * 0.8 / 1.6 - 1
  CompetenceResult r = Competence(R("cubes", 0.8, 5), R("car", 0.6, 3), "cubes");
  EXPECT_DOUBLE_EQ(r.value, 1.5);
  EXPECT_EQ(r.branch, CompetenceCase::kFirstTarget);
}

TEST(CompetenceTest, SecondResultIsTheTarget) {
  // b_g != b1, b_g = b2: n2 p2 / (1 + p1) + c1 = 5 * 0.6 / 1.8 - 1
  CompetenceResult r = Competence(R("car", 0.8, 3), R("cubes", 0.6, 5), "cubes");
  EXPECT_DOUBLE_EQ(r.value, 3.0 / 1.8 - 1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kSecondTarget);
}

TEST(CompetenceTest, NeitherResultIsTheTarget) {
  CompetenceResult r = Competence(R("car", 0.8, 3), R("bear", 0.6, 2), "cubes");
  EXPECT_DOUBLE_EQ(r.value, -1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kNeither);
  // b1 = b2, both another object
  r = Competence(R("car", 0.8, 3), R("car", 0.7, 3), "cubes");
  EXPECT_DOUBLE_EQ(r.value, -1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kNeither);
}

TEST(CompetenceTest, NothingRecognised) {
  CompetenceResult r = Competence(std::nullopt, std::nullopt, "cubes");
  EXPECT_DOUBLE_EQ(r.value, -1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kNeither);
}

TEST(CompetenceTest, SingleResultIsASecondWithZeroLikelihood) {
  // no second result: p2 = 0, so n1 p1 / (1 + 0) + c1 = 4 * 0.5 - 1
  CompetenceResult r = Competence(R("cubes", 0.5, 4), std::nullopt, "cubes");
  EXPECT_DOUBLE_EQ(r.value, 1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kFirstTarget);
  r = Competence(R("car", 0.5, 4), std::nullopt, "cubes");
  EXPECT_DOUBLE_EQ(r.value, -1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kNeither);
}

TEST(CompetenceTest, UnknownLabelIsNoObject) {
  // the recogniser's "unknown" first, the target second: the third branch, n2 p2 / (1 + p1)
  CompetenceResult r = Competence(R("unknown", 0.3, 0), R("cubes", 0.2, 2), "cubes");
  EXPECT_DOUBLE_EQ(r.value, 2 * 0.2 / 1.3 - 1.0);
  EXPECT_EQ(r.branch, CompetenceCase::kSecondTarget);
}

TEST(CompetenceTest, ConstantC1IsAddedInEveryBranch) {
  const double c1 = 0.25;
  EXPECT_DOUBLE_EQ(Competence(R("a", 0.5, 2), R("a", 0.5, 2), "a", c1).value, 1.0 + c1);
  EXPECT_DOUBLE_EQ(Competence(R("a", 0.5, 2), R("b", 0.25, 1), "a", c1).value, 0.8 + c1);
  EXPECT_DOUBLE_EQ(Competence(R("b", 0.25, 1), R("a", 0.25, 2), "a", c1).value, 0.4 + c1);
  EXPECT_DOUBLE_EQ(Competence(R("b", 0.5, 2), R("c", 0.5, 2), "a", c1).value, c1);
  EXPECT_DOUBLE_EQ(Competence(std::nullopt, std::nullopt, "a", c1).value, c1);
}

TEST(CompetenceTest, MoreViewsAndBetterMarginRaiseCompetence) {
  const double few = Competence(R("a", 0.8, 2), R("b", 0.5, 2), "a").value;
  const double many = Competence(R("a", 0.8, 6), R("b", 0.5, 2), "a").value;
  const double confused = Competence(R("a", 0.8, 6), R("b", 0.8, 2), "a").value;
  EXPECT_GT(many, few);
  EXPECT_LT(confused, many);
}

TEST(CompetenceTest, RejectsInconsistentInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(Competence(R("a", 1.2, 1), std::nullopt, "a"), Error);
  EXPECT_THROW(Competence(R("a", -0.1, 1), std::nullopt, "a"), Error);
  EXPECT_THROW(Competence(R("a", nan, 1), std::nullopt, "a"), Error);
  EXPECT_THROW(Competence(R("a", 0.5, -1), std::nullopt, "a"), Error);
  EXPECT_THROW(Competence(R("a", 0.5, 1), R("b", 0.6, 1), "a"), Error);  // not ranked
  EXPECT_THROW(Competence(std::nullopt, R("a", 0.5, 1), "a"), Error);    // second without first
  EXPECT_THROW(Competence(R("a", 0.6, 2), R("a", 0.5, 3), "a"), Error);  // same label, n1 != n2
  EXPECT_THROW(Competence(R("a", 0.6, 2), std::nullopt, ""), Error);
  EXPECT_THROW(Competence(R("a", 0.6, 2), std::nullopt, "a", nan), Error);
}

TEST(CompetenceTest, FromARankedList) {
  std::vector<RankedLabel> ranked = {R("car", 0.8, 3), R("cubes", 0.6, 5), R("cubes", 0.5, 5)};
  EXPECT_DOUBLE_EQ(Competence(ranked, "cubes").value, 3.0 / 1.8 - 1.0);  // only the top two
  EXPECT_DOUBLE_EQ(Competence(std::span(ranked).first(1), "car").value, 3 * 0.8 - 1.0);
  EXPECT_DOUBLE_EQ(Competence(std::span<const RankedLabel>(), "car", -0.5).value, -0.5);
}

TEST(CompetenceTest, CaseNames) {
  EXPECT_STREQ(CompetenceCaseName(CompetenceCase::kBothTarget), "both_target");
  EXPECT_STREQ(CompetenceCaseName(CompetenceCase::kFirstTarget), "first_target");
  EXPECT_STREQ(CompetenceCaseName(CompetenceCase::kSecondTarget), "second_target");
  EXPECT_STREQ(CompetenceCaseName(CompetenceCase::kNeither), "neither");
}

}  // namespace
}  // namespace macsi::curiosity
