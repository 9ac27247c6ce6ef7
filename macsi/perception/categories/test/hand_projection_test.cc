#include "macsi/perception/categories/hand_projection.h"

#include <gtest/gtest.h>

#include "macsi/perception/motion/synthetic_scene.h"

namespace macsi::perception {
namespace {

TEST(HandProjectionTest, PositionAndVelocityMatchFiniteDifferences) {
  const CameraModel cam = OverheadCamera();
  Proprioception p;
  HandState& h = p.hands[static_cast<int>(Arm::kRight)];
  h.pose.translation() = Vec3(0.55, -0.1, 0.12);
  h.linear_velocity = Vec3(0.1, 0.2, -0.05);
  const auto hands = ProjectHands(p, cam);
  ASSERT_TRUE(hands[1]);
  const Vec2 expected = cam.intrinsics.Project(cam.T_robot_camera.inverse() * h.pose.translation());
  EXPECT_NEAR((hands[1]->pixel - expected).norm(), 0, 1e-9);
  EXPECT_TRUE(hands[1]->in_image);
  // velocity: derivative of the projection along the motion
  const double dt = 1e-5;
  const Vec2 later = cam.intrinsics.Project(cam.T_robot_camera.inverse() * (h.pose.translation() + dt * h.linear_velocity));
  EXPECT_NEAR(((later - expected) / dt - hands[1]->velocity_px_s).norm(), 0, 1e-2);
  // the left hand at the robot's origin is behind this camera? it is below and behind: still in
  // front of the optical centre, but far outside the image
  ASSERT_TRUE(hands[0]);
  EXPECT_FALSE(hands[0]->in_image);
}

TEST(HandProjectionTest, HandBehindTheCameraIsNotProjected) {
  const CameraModel cam = OverheadCamera();
  Proprioception p;
  p.hands[0].pose.translation() = cam.T_robot_camera * Vec3(0, 0, -0.2);
  EXPECT_FALSE(ProjectHands(p, cam)[0]);
}

}  // namespace
}  // namespace macsi::perception
