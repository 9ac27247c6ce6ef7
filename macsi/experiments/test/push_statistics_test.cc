#include "macsi/experiments/push_statistics.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "macsi/experiments/push_experiment.h"

namespace macsi::experiments {
namespace {

TEST(PushStatisticsTest, ClassesFollowThePapersThresholds) {
  EXPECT_EQ(ClassifyRolling(0.45), RollingClass::kRollsFreely);
  EXPECT_EQ(ClassifyRolling(0.301), RollingClass::kRollsFreely);
  EXPECT_EQ(ClassifyRolling(0.30), RollingClass::kRollsAlongAxis);  // "more than 0.3 m"
  EXPECT_EQ(ClassifyRolling(0.2), RollingClass::kRollsAlongAxis);
  EXPECT_EQ(ClassifyRolling(0.15), RollingClass::kDoesNotRoll);
  EXPECT_EQ(ClassifyRolling(0.08), RollingClass::kDoesNotRoll);
  EXPECT_EQ(ClassifyRolling(-0.4), RollingClass::kDoesNotRoll);  // moved against the push
  EXPECT_EQ(ClassifyRolling(0.2, {.free_m = 0.18, .axis_m = 0.1}), RollingClass::kRollsFreely);
  EXPECT_STREQ(RollingClassName(RollingClass::kRollsAlongAxis), "rolls_along_axis");
}

TEST(PushStatisticsTest, QuartilesInterpolateBetweenOrderStatistics) {
  // numpy.percentile([1, 2, 3, 4], [25, 50, 75]) = 1.75, 2.5, 3.25
  const Quartiles q = QuartilesOf({4, 1, 3, 2});
  EXPECT_EQ(q.n, 4);
  EXPECT_DOUBLE_EQ(q.q1, 1.75);
  EXPECT_DOUBLE_EQ(q.median, 2.5);
  EXPECT_DOUBLE_EQ(q.q3, 3.25);
  const Quartiles one = QuartilesOf({0.2});
  EXPECT_DOUBLE_EQ(one.q1, 0.2);
  EXPECT_DOUBLE_EQ(one.q3, 0.2);
  const Quartiles none = QuartilesOf({});
  EXPECT_EQ(none.n, 0);
  EXPECT_DOUBLE_EQ(none.median, 0);
}

TEST(PushStatisticsTest, SummaryCountsOnlyMeasuredPushes) {
  std::vector<PushMeasure> p(5);
  const double dy[] = {0.35, 0.40, 0.32, 0.5};
  for (int i = 0; i < 4; ++i) {
    p[i].measured = true;
    p[i].displacement = Vec3(0.01 * i, dy[i], i == 3 ? -0.05 : 0.001);
    p[i].view_changed = i % 2 == 0;
    p[i].true_displacement = p[i].displacement + Vec3(0.002, -0.004, 0.0);
  }
  p[4].measured = false;  // lost at post: not counted
  p[4].displacement = Vec3(9, 9, 9);
  const PushSummary s = SummarisePushes(p);
  EXPECT_EQ(s.trials, 5);
  EXPECT_EQ(s.measured, 4);
  EXPECT_DOUBLE_EQ(s.dy.median, 0.375);
  EXPECT_EQ(s.rolling, RollingClass::kRollsFreely);
  EXPECT_DOUBLE_EQ(s.view_change_rate, 0.5);
  EXPECT_DOUBLE_EQ(s.topple_rate, 0.25);
  EXPECT_EQ(s.validated, 4);
  EXPECT_NEAR(s.perceived_vs_true_error.x(), 0.002, 1e-12);
  EXPECT_NEAR(s.perceived_vs_true_error.y(), 0.004, 1e-12);
  EXPECT_EQ(s.true_turn_rate, 0.0);  // no true rotation recorded
}

TEST(PushStatisticsTest, RotationSeparatesATurnOnTheSpotFromAChangeOfSide) {
  const Mat3 start = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  // a quarter turn about the vertical: rotated, on the same side
  const RotationChange turn = RotationBetween(start, Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()) * start);
  EXPECT_NEAR(turn.angle_deg, 90, 1e-9);
  EXPECT_NEAR(turn.tilt_deg, 0, 1e-6);
  // tipped over onto the next face, whichever way it faces
  const RotationChange tip = RotationBetween(start, Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()) * start);
  EXPECT_NEAR(tip.angle_deg, 90, 1e-9);
  EXPECT_NEAR(tip.tilt_deg, 90, 1e-9);
  EXPECT_NEAR(RotationBetween(start, start).angle_deg, 0, 1e-6);

  std::vector<PushMeasure> p(3);
  const double angle[] = {10, 90, 95}, tilt[] = {0, 0, 90};
  for (int i = 0; i < 3; ++i) {
    p[i].measured = true;
    p[i].true_rotation_deg = angle[i];
    p[i].true_tilt_deg = tilt[i];
  }
  const PushSummary s = SummarisePushes(p);
  EXPECT_DOUBLE_EQ(s.true_rotation_median_deg, 90);
  EXPECT_DOUBLE_EQ(s.true_turn_rate, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.true_tilt_rate, 1.0 / 3);
}

TEST(PushStatisticsTest, ObjectSummaryHasTheKeysThePlotsRead) {
  nlohmann::json trials = nlohmann::json::array();
  for (int i = 0; i < 3; ++i)
    trials.push_back({{"trial", i + 1}, {"side", i % 2 ? "lying" : "upright"}, {"measured", true},
                      {"displacement", {0.0, 0.1 + 0.1 * i, 0.0}}, {"view_changed", i == 1}, {"n_views", i + 1}});
  trials.push_back({{"trial", 4}, {"side", "upright"}, {"measured", false}, {"n_views", 4}});
  const nlohmann::json s = SummariseObjectTrials(trials, {});
  for (const char* k : {"median_dx", "q1_dx", "q3_dx", "median_dy", "q1_dy", "q3_dy", "median_dz", "q1_dz", "q3_dz",
                        "view_change_rate", "n_views", "rolling_class", "perceived_vs_true_error_m"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_DOUBLE_EQ(s["median_dy"].get<double>(), 0.2);
  EXPECT_EQ(s["rolling_class"], "rolls_along_axis");
  EXPECT_EQ(s["n_views"], 4);
  EXPECT_EQ(s["measured"], 3);
  EXPECT_NEAR(s["view_change_rate"].get<double>(), 1.0 / 3, 1e-12);
  EXPECT_EQ(s["perceived_vs_true_error_m"]["n"], 0);
  // per side: upright 0.1 and 0.3 (median 0.2), lying 0.2
  EXPECT_DOUBLE_EQ(s["by_side"]["upright"]["median_dy"].get<double>(), 0.2);
  EXPECT_EQ(s["by_side"]["upright"]["trials"], 3);
  EXPECT_EQ(s["by_side"]["lying"]["measured"], 1);
}

}  // namespace
}  // namespace macsi::experiments
