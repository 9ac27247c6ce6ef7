// The camera calibration routine: the robot finds the overhead camera's pose from its own hand.
#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "macsi/action/calibration.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/sim/world.h"

namespace macsi::action {
namespace {

TEST(FitRigidTransformTest, RecoversAKnownTransform) {
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  T.translation() = Vec3(0.1, -0.4, 1.2);
  Rng rng(3);
  std::vector<Vec3> a, b;
  for (int i = 0; i < 10; ++i) {
    a.emplace_back(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    b.push_back(T * a.back());
  }
  const Pose fit = FitRigidTransform(a, b);
  EXPECT_LT((fit.matrix() - T.matrix()).norm(), 1e-9);
  EXPECT_THROW(FitRigidTransform({Vec3::Zero()}, {Vec3::Zero()}), Error);
}

TEST(DetectMarkerTest, NothingMagentaNothingFound) {
  RgbdFrame f;
  f.bgr = cv::Mat(60, 80, CV_8UC3, cv::Scalar(40, 120, 200));
  f.depth = cv::Mat(60, 80, CV_32F, cv::Scalar(1.0f));
  f.camera.intrinsics = {100, 100, 39.5, 29.5, 80, 60};
  EXPECT_FALSE(DetectMarker(f, cv::Mat(), {}).has_value());
  // a magenta disc at 1 m: found, its centre a little behind the surface
  cv::circle(f.bgr, cv::Point(50, 20), 5, cv::Scalar(255, 0, 255), -1);
  const auto d = DetectMarker(f, cv::Mat(), {});
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(d->pixel.x(), 50, 0.5);
  EXPECT_NEAR(d->position_camera.z(), 1.008, 0.002);
  // unchanged since the background: not the moving hand
  EXPECT_FALSE(DetectMarker(f, f.bgr.clone(), {}).has_value());
}

TEST(CalibrationTest, TheRobotFindsTheOverheadCameraWithItsHand) {
  const sim::ObjectCatalogue cat = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
  sim::SceneSpec scene;
  scene.camera.noise = true;  // Kinect-like depth noise: the residual stays small
  auto world = sim::World::Create(scene, cat);
  body::MujocoBody body(*world);
  TimeObserver none;
  const CalibrationResult r =
      CalibrateCamera(body, [&] { return world->Render(sim::kOverheadCamera); }, CalibrationConfig{}, none);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GE(r.detections, 10);
  EXPECT_LT(r.rms_residual_m, 0.006);
  // compared with the world's nominal pose (never given to the routine)
  const Pose nominal = world->Camera(sim::kOverheadCamera).T_robot_camera;
  EXPECT_LT((r.T_robot_camera.translation() - nominal.translation()).norm(), 0.015);
  EXPECT_LT(Eigen::AngleAxisd(r.T_robot_camera.linear() * nominal.linear().transpose()).angle(), 0.02);
}

}  // namespace
}  // namespace macsi::action
