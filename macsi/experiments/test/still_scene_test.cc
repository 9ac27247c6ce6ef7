// The still look of the experiments (pre, post, the evaluation images) on rendered scenes.
#include "macsi/experiments/still_scene.h"

#include <gtest/gtest.h>

#include "macsi/body/mujoco_body.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/sim/catalogue.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {
namespace {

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

    // with the tracking pipeline's 6 passes the body stays unlabelled and head and tail, more
    // than merge_gap_px apart, are two objects
    StillSceneConfig six;
    six.segments.grow_iterations = 6;
    EXPECT_GT(ObserveStillScene(frame, nullptr, hands, six).objects.size(), 1u) << "yaw " << yaw;
  }
}

}  // namespace
}  // namespace macsi::experiments
