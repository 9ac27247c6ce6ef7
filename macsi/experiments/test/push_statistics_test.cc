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
    p[i].view_changed = i < 2;  // the push that barely turned it, and the quarter turn
  }
  const PushSummary s = SummarisePushes(p);
  EXPECT_DOUBLE_EQ(s.true_rotation_median_deg, 90);
  EXPECT_DOUBLE_EQ(s.true_turn_rate, 2.0 / 3);
  EXPECT_DOUBLE_EQ(s.true_tilt_rate, 1.0 / 3);
  // the view changed after a 10° turn: nothing the object did explains it
  EXPECT_DOUBLE_EQ(s.unexplained_view_change_rate, 1.0 / 3);
}

PushMeasure Push(double dy, double axis_to_push_deg, double elongation = 2, double dz = 0) {
  PushMeasure p;
  p.measured = true;
  p.displacement = Vec3(0, dy, dz);
  p.axis = TableAxis{.to_push_deg = axis_to_push_deg, .elongation = elongation};
  return p;
}

TEST(PushStatisticsTest, ADirectionThatRollsShowsTheAxisTheMedianHides) {
  // a toy car: rolls 0.22 m pushed end-on (a third of the yaws), slides 0.09 m pushed on its side
  std::vector<PushMeasure> car;
  for (int i = 0; i < 4; ++i) car.push_back(Push(0.22, 10 + 5 * i));
  for (int i = 0; i < 8; ++i) car.push_back(Push(0.09, 50 + 5 * i));
  const PushSummary s = SummarisePushes(car);
  EXPECT_EQ(s.rolling, RollingClass::kDoesNotRoll);  // the paper's median rule
  EXPECT_EQ(s.by_direction.along.n, 4);
  EXPECT_EQ(s.by_direction.across.n, 8);
  EXPECT_DOUBLE_EQ(s.by_direction.along.median, 0.22);
  EXPECT_EQ(s.by_direction.rolling, RollingClass::kRollsAlongAxis);
  EXPECT_EQ(s.by_direction.rolls_when_pushed, "along");

  // a lying can rolls when its side is pushed
  std::vector<PushMeasure> can = {Push(0.09, 5), Push(0.09, 20), Push(0.09, 30), Push(0.2, 60), Push(0.19, 80)};
  EXPECT_EQ(SummarisePushes(can).by_direction.rolls_when_pushed, "across");

  // a box slides either way
  std::vector<PushMeasure> box = {Push(0.08, 5), Push(0.09, 20), Push(0.08, 60), Push(0.07, 80)};
  EXPECT_EQ(SummarisePushes(box).by_direction.rolling, RollingClass::kDoesNotRoll);

  // one push is not a direction
  std::vector<PushMeasure> once = {Push(0.3, 5), Push(0.08, 60), Push(0.08, 70), Push(0.08, 80)};
  EXPECT_EQ(SummarisePushes(once).by_direction.rolling, RollingClass::kDoesNotRoll);

  // a ball: no axis, and the median alone says it rolls freely
  std::vector<PushMeasure> ball = {Push(0.4, 10, 1.05), Push(0.38, 70, 1.1), Push(0.45, 40, 1.0)};
  const DirectionalRolling b = SummarisePushes(ball).by_direction;
  EXPECT_EQ(b.rolling, RollingClass::kRollsFreely);
  EXPECT_EQ(b.round, 3);
  EXPECT_EQ(b.along.n + b.across.n, 0);
}

TEST(PushStatisticsTest, APushThatToppledTheObjectIsNotRolling) {
  // a standing toy knocked over on its side lands 0.17 m away and 5 cm lower: not rolling
  std::vector<PushMeasure> p = {Push(0.08, 10), Push(0.07, 20), Push(0.17, 60, 2, -0.05), Push(0.18, 70, 2, -0.06),
                                Push(0.08, 80)};
  const DirectionalRolling d = SummarisePushes(p).by_direction;
  EXPECT_EQ(d.toppled, 2);
  EXPECT_EQ(d.across.n, 1);
  EXPECT_EQ(d.rolling, RollingClass::kDoesNotRoll);
  // a push without a perceived axis counts as round
  PushMeasure no_axis = Push(0.1, 0);
  no_axis.axis.reset();
  EXPECT_EQ(SummarisePushes({no_axis}).by_direction.round, 1);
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
  // no perceived axis recorded: the class by direction falls back on the median of each side
  EXPECT_EQ(s["by_direction"]["round"], 3);
  EXPECT_EQ(s["rolling_class_by_direction"], "rolls_along_axis");
  EXPECT_EQ(s["rolls_when_pushed"], "");
}

TEST(PushStatisticsTest, ObjectRollsAlongAnAxisOnTheSideWhereItDoes) {
  // a toy car: on its wheels it rolls when pushed end-on, on its roof it slides either way
  nlohmann::json trials = nlohmann::json::array();
  auto add = [&](const char* side, double dy, double axis) {
    trials.push_back({{"trial", trials.size() + 1}, {"side", side}, {"measured", true},
                      {"displacement", {0.0, dy, 0.0}}, {"view_changed", false}, {"n_views", 1},
                      {"pre", {{"axis_to_push_deg", axis}, {"elongation", 2.0}}}});
  };
  for (double a : {5, 15, 25}) add("on_wheels", 0.22, a);
  for (double a : {55, 70, 80, 85}) add("on_wheels", 0.09, a);
  for (double a : {5, 10, 20, 30, 40, 60, 70, 80}) add("upside_down", 0.08, a);
  const nlohmann::json s = SummariseObjectTrials(trials, {});
  EXPECT_EQ(s["rolling_class"], "does_not_roll");
  EXPECT_EQ(s["by_direction"]["along"]["pushes"], 8);
  EXPECT_EQ(s["by_direction"]["rolling_class"], "does_not_roll");  // over both sides it slides
  EXPECT_EQ(s["by_side"]["on_wheels"]["by_direction"]["rolling_class"], "rolls_along_axis");
  EXPECT_EQ(s["rolling_class_by_direction"], "rolls_along_axis");
  EXPECT_EQ(s["rolls_when_pushed"], "along");
  EXPECT_EQ(s["rolls_on_side"], "on_wheels");
}

}  // namespace
}  // namespace macsi::experiments
