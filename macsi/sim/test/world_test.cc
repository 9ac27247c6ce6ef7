#include "macsi/sim/world.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "macsi/common/error.h"

#include "macsi/sim/ground_truth.h"
#include "macsi/sim/test/test_util.h"

namespace macsi::sim {
namespace {

using testing::At;
using testing::Scene;
using testing::Toys;

TEST(WorldTest, DepthOfTableEqualsRayDistance) {
  auto world = World::Create(Scene({}), Toys());
  RgbdFrame f = world->Render(kOverheadCamera, false);
  const CameraIntrinsics& k = f.camera.intrinsics;
  const Mat3 R = f.camera.T_robot_camera.linear();
  const Vec3 c = f.camera.T_robot_camera.translation();
  std::vector<double> err;
  double worst = 0;
  for (int v = 0; v < k.height; v += 4) {
    for (int u = 0; u < k.width; u += 4) {
      const Vec3 ray = R * Vec3((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
      if (ray.z() >= -1e-6) continue;
      const double t = -c.z() / ray.z();  // depth along the optical axis (ray has unit z)
      const Vec3 hit = c + t * ray;
      // the table top, away from the robot's body and hands and from its edges
      if (hit.x() < 0.45 || hit.x() > 0.85 || std::fabs(hit.y()) > 0.6) continue;
      const double e = std::fabs(f.depth.at<float>(v, u) - t);
      err.push_back(e);
      worst = std::max(worst, e);
    }
  }
  ASSERT_GT(err.size(), 1000u);
  EXPECT_LT(worst, 0.002) << "worst table depth error " << worst << " m";
}

TEST(WorldTest, SphereProjectsWherePinholeModelPredicts) {
  auto world = World::Create(Scene({At("violet_sphere", 0.42, 0.12)}), Toys());
  RgbdFrame f = world->Render(kOverheadCamera, false);
  const Vec3 centre = ground_truth::ObjectStateOf(*world, "violet_sphere").pose.translation();
  EXPECT_NEAR(centre.z(), 0.055, 0.002);  // resting on the table
  const Vec2 uv = f.camera.intrinsics.Project(f.camera.T_robot_camera.inverse() * centre);
  // the silhouette centroid of a small sphere is the projection of its centre to well under 1 px
  cv::Mat seg = ground_truth::Segmentation(*world, kOverheadCamera);
  double su = 0, sv = 0;
  long n = 0;
  for (int v = 0; v < seg.rows; ++v)
    for (int u = 0; u < seg.cols; ++u)
      if (seg.at<int>(v, u) == 0) {
        su += u;
        sv += v;
        ++n;
      }
  ASSERT_GT(n, 500);
  EXPECT_NEAR(su / n, uv.x(), 1.0);
  EXPECT_NEAR(sv / n, uv.y(), 1.0);
}

TEST(WorldTest, SameSceneAndSeedGiveIdenticalFramesAndTrajectories) {
  auto scene = Scene({At("blue_ball", 0.35, 0.0), At("cubes", 0.4, 0.2, 30), At("red_bear", 0.35, -0.2)}, 5, true);
  auto a = World::Create(scene, Toys());
  auto b = World::Create(scene, Toys());
  for (int k = 0; k < 3; ++k) {
    a->StepFor(0.2);
    b->StepFor(0.2);
    RgbdFrame fa = a->Render(kOverheadCamera), fb = b->Render(kOverheadCamera);
    EXPECT_EQ(cv::norm(fa.bgr, fb.bgr, cv::NORM_INF), 0);
    EXPECT_EQ(std::memcmp(fa.depth.data, fb.depth.data, fa.depth.total() * sizeof(float)), 0);
  }
  EXPECT_EQ(a->SaveState(), b->SaveState());
}

TEST(WorldTest, NoiseChangesDepthButNotColour) {
  auto world = World::Create(Scene({At("green_box", 0.4, 0.0)}, 3, true), Toys());
  RgbdFrame clean = world->Render(kOverheadCamera, false);
  RgbdFrame noisy = world->Render(kOverheadCamera, true);
  EXPECT_EQ(cv::norm(clean.bgr, noisy.bgr, cv::NORM_INF), 0);
  cv::Mat both = (clean.depth > 0) & (noisy.depth > 0);
  cv::Mat diff;
  cv::absdiff(clean.depth, noisy.depth, diff);
  const double mean_abs = cv::mean(diff, both)[0];
  EXPECT_GT(mean_abs, 0.0005);
  EXPECT_LT(mean_abs, 0.006);
  const double holes = 1.0 - cv::countNonZero(noisy.depth > 0) / static_cast<double>(noisy.depth.total());
  EXPECT_GT(holes, 0.001);
  EXPECT_LT(holes, 0.05);
}

TEST(WorldTest, ObjectsStayStillWithRobotAndCaregiverAway) {
  auto world = World::Create(Scene({At("gray_dog", 0.4, 0.25, 20), At("blue_ball", 0.36, 0.0),
                                    At("red_bear", 0.4, -0.22), At("yellow_car", 0.6, 0.1, 90),
                                    At("cubes", 0.6, -0.15, 45)}),
                             Toys());
  const auto before = ground_truth::ObjectStates(*world);
  world->StepFor(3.0);
  const auto after = ground_truth::ObjectStates(*world);
  for (size_t i = 0; i < before.size(); ++i) {
    const double moved = (after[i].pose.translation() - before[i].pose.translation()).norm();
    const double turned = Eigen::AngleAxisd(before[i].pose.linear().transpose() * after[i].pose.linear()).angle();
    EXPECT_LT(moved, 0.001) << before[i].id;
    EXPECT_LT(turned, 0.01) << before[i].id << " turned " << turned << " rad";
  }
}

TEST(WorldTest, StateSnapshotContinuesIdentically) {
  auto scene = Scene({At("blue_ball", 0.35, 0.0), At("yellow_car", 0.45, 0.2, 10)}, 9, true);
  auto a = World::Create(scene, Toys());
  a->StepFor(0.1);
  const std::string snap = a->SaveState();
  a->StepFor(0.3);
  RgbdFrame fa = a->Render(kOverheadCamera);
  auto b = World::Create(scene, Toys());
  b->RestoreState(snap);
  b->StepFor(0.3);
  RgbdFrame fb = b->Render(kOverheadCamera);
  EXPECT_EQ(a->SaveState(), b->SaveState());
  EXPECT_EQ(std::memcmp(fa.depth.data, fb.depth.data, fa.depth.total() * sizeof(float)), 0);
  EXPECT_THROW(b->RestoreState(snap.substr(0, snap.size() / 2)), Error);
}

TEST(WorldTest, HeadCameraSeesTheTable) {
  auto world = World::Create(Scene({At("red_bear", 0.35, 0.0)}), Toys());
  RgbdFrame f = world->Render(kHeadCamera, false);
  EXPECT_EQ(f.bgr.cols, 320);
  cv::Mat seg = ground_truth::Segmentation(*world, kHeadCamera);
  EXPECT_GT(cv::countNonZero(seg == 0), 200) << "the bear in front of the robot is in the head camera's view";
}

TEST(WorldTest, YcbObjectsLoadAndRest) {
  const auto ycb_dir = DefaultSharedDataDir() / "ycb";
  if (!std::filesystem::exists(ycb_dir / "includes")) GTEST_SKIP() << "no YCB data at " << ycb_dir;
  ObjectCatalogue cat = ObjectCatalogue::LoadYcb(ycb_dir);
  ASSERT_EQ(cat.ids().size(), 10u);
  auto world = World::Create(Scene({At("cracker_box", 0.45, -0.2), At("mustard_bottle", 0.45, 0.1),
                                    At("tomato_soup_can", 0.65, 0.0)}),
                             cat);
  world->StepFor(1.0);
  for (const auto& s : ground_truth::ObjectStates(*world)) {
    EXPECT_LT(s.max_body_speed, 0.005) << s.id;
    EXPECT_GT(s.pose.translation().z(), -0.01) << s.id;
  }
  cv::Mat seg = ground_truth::Segmentation(*world, kOverheadCamera);
  for (int i = 0; i < 3; ++i) EXPECT_GT(cv::countNonZero(seg == i), 300) << cat.ids()[i];
}

}  // namespace
}  // namespace macsi::sim
