// The still look of the experiments (pre, post, the evaluation images) on rendered scenes.
#include "macsi/experiments/still_scene.h"

#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "macsi/body/mujoco_body.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/sim/catalogue.h"
#include "macsi/sim/ground_truth.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {
namespace {

// Two squares with two empty columns between them touch within a gap of 3 px and not of 2; a
// mask in the image's corner, whose grown box the image clips, touches neither.
TEST(MaskProximityTest, MasksTouchWithinTheGap) {
  cv::Mat a(40, 60, CV_8UC1, cv::Scalar(0)), b = a.clone(), corner = a.clone();
  const cv::Rect ra(10, 10, 8, 8), rb(20, 12, 6, 6), rc(0, 0, 3, 3);
  a(ra).setTo(255);
  b(rb).setTo(255);
  corner(rc).setTo(255);
  const MaskProximity wide({a, b, corner}, {ra, rb, rc}, 3), narrow({a, b, corner}, {ra, rb, rc}, 2);
  EXPECT_TRUE(wide.Touch(0, 1));
  EXPECT_TRUE(wide.Touch(1, 0));
  EXPECT_FALSE(narrow.Touch(0, 1));
  EXPECT_FALSE(wide.Touch(0, 2));
  EXPECT_FALSE(wide.Touch(2, 1));
  EXPECT_EQ(wide.size(), 3);
}

// The chicken standing, tail away from the robot, as the biased caregiver presents it: seen from
// above its head is 5-9 cm nearer the sensor than the body around it, and the segmenter cuts the
// body off along that discontinuity and along the crease at the tail.
TEST(StillSceneTest, AStandingChickenIsOneObject) {
  const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
  const auto hands = HomeHandPositions(body::MujocoBodyConfig{});
  for (const double yaw : {3.11, -3.12, 3.05}) {
    sim::SceneSpec scene;
    scene.seed = 5;
    scene.objects.push_back({"chicken", Vec2(0.36, -0.01), yaw, "upright"});
    auto world = sim::World::Create(scene, catalogue);
    const RgbdFrame frame = world->Render(sim::kOverheadCamera);

    const StillScene seen = ObserveStillScene(frame, nullptr, hands, StillSceneConfig{});
    ASSERT_EQ(seen.objects.size(), 1u) << "yaw " << yaw;
    EXPECT_GT(seen.objects[0].area_px, 1000) << "yaw " << yaw;  // head, body and tail

    // with the tracking pipeline's 6 passes and 120 px pieces the body stays unlabelled and head
    // and tail, more than merge_gap_px apart, are two objects
    StillSceneConfig six;
    six.segments.grow_iterations = 6;
    six.segments.min_area_px = 120;
    EXPECT_GT(ObserveStillScene(frame, nullptr, hands, six).objects.size(), 1u) << "yaw " << yaw;
  }
}

// The share of the object's true pixels (segmentation render) the look's single object holds.
double MaskRecall(const sim::World& world, const StillScene& seen, const std::string& id) {
  if (!seen.single()) return 0;
  const cv::Mat truth = sim::ground_truth::Segmentation(world, sim::kOverheadCamera) ==
                        sim::ground_truth::ObjectIndex(world, id);
  const int visible = cv::countNonZero(truth);
  EXPECT_GT(visible, 0) << id << " is not in view";
  return visible > 0 ? static_cast<double>(cv::countNonZero(truth & seen.single()->mask)) / visible : 0.0;
}

// The sitting bear seen from above: its arms and feet lie lower than its belly and head, beyond a
// depth discontinuity, and the segmenter cuts them off as pieces under its 120 px that no growth
// gives back across the jump. The still look keeps them as segments of their own and merges them
// into the bear; with the segmenter's 120 px they were dropped, and up to an eighth of the bear
// with them.
TEST(StillSceneTest, ASittingBearKeepsItsArmsAndFeet) {
  const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
  const auto hands = HomeHandPositions(body::MujocoBodyConfig{});
  StillSceneConfig dropping;
  dropping.segments.min_area_px = 120;
  double worst_dropping = 1;
  for (int k = 0; k < 12; ++k) {
    const double yaw = -3.1 + 0.52 * k;
    sim::SceneSpec scene;
    scene.seed = 5;
    scene.objects.push_back({"red_bear", Vec2(0.38, -0.07), yaw, "sitting"});
    auto world = sim::World::Create(scene, catalogue);
    const RgbdFrame frame = world->Render(sim::kOverheadCamera);
    EXPECT_GT(MaskRecall(*world, ObserveStillScene(frame, nullptr, hands, StillSceneConfig{}), "red_bear"), 0.96)
        << "yaw " << yaw;
    worst_dropping = std::min(worst_dropping, MaskRecall(*world, ObserveStillScene(frame, nullptr, hands, dropping), "red_bear"));
  }
  EXPECT_LT(worst_dropping, 0.92);
}

}  // namespace
}  // namespace macsi::experiments
