#include "macsi/experiments/evaluation/metrics.h"

#include <gtest/gtest.h>

namespace macsi::experiments {
namespace {

TEST(MetricsTest, CountsCorrectAndFMeasurePerLabel) {
  // bear: 2 of 3 right, one mistaken for cubes; cubes: 1 right, one unknown
  const std::vector<std::string> truth = {"bear", "bear", "bear", "cubes", "cubes"};
  const std::vector<std::string> pred = {"bear", "cubes", "bear", "cubes", ""};
  const RecognitionScores s = Score(truth, pred);
  EXPECT_EQ(s.correct, 3);
  EXPECT_EQ(s.total, 5);
  const LabelScores& bear = s.per_label.at("bear");
  EXPECT_DOUBLE_EQ(bear.precision(), 1.0);
  EXPECT_DOUBLE_EQ(bear.recall(), 2.0 / 3);
  EXPECT_DOUBLE_EQ(bear.f_measure(), 0.8);
  const LabelScores& cubes = s.per_label.at("cubes");
  EXPECT_DOUBLE_EQ(cubes.precision(), 0.5);
  EXPECT_DOUBLE_EQ(cubes.recall(), 0.5);
  EXPECT_NEAR(s.macro_f_measure(), (0.8 + 0.5) / 2, 1e-12);
}

TEST(MetricsTest, PredictionsOfUnseenLabelsAreWrongButScoreNoLabel) {
  const RecognitionScores s = Score({"a", "b"}, {"hand", "b"});
  EXPECT_EQ(s.correct, 1);
  EXPECT_EQ(s.per_label.count("hand"), 0u);
  EXPECT_DOUBLE_EQ(s.per_label.at("a").recall(), 0.0);
}

}  // namespace
}  // namespace macsi::experiments
