#include "macsi/perception/categories/held_object.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "macsi/perception/categories/hand_projection.h"
#include "macsi/perception/motion/synthetic_scene.h"

namespace macsi::perception {
namespace {

// A hand entity (robot) covering the grasp point and an object entity whose mask is where the
// object stood before the hand lifted it (stale). Image 640x480, flat depth 0.7 m.
struct Fixture {
  CameraModel camera = OverheadCamera();
  Proprioception p;
  SceneEntities scene;
  cv::Mat depth;
  Vec2 grasp_px;

  explicit Fixture(double touch) {
    HandState& h = p.hands[static_cast<int>(Arm::kRight)];
    h.pose.translation() = Vec3(0.45, -0.1, 0.12);
    h.finger_touch_left = h.finger_touch_right = touch;
    const auto hands = ProjectHands(p, camera);
    grasp_px = hands[1]->pixel;
    depth = cv::Mat(camera.intrinsics.height, camera.intrinsics.width, CV_32F, cv::Scalar(hands[1]->depth_m));
    scene.image_size = depth.size();
    scene.labels = cv::Mat(depth.size(), CV_16U, cv::Scalar(0));
    const cv::Point g(cvRound(grasp_px.x()), cvRound(grasp_px.y()));
    cv::rectangle(scene.labels, cv::Rect(g - cv::Point(40, 40), cv::Size(80, 80)), cv::Scalar(1), cv::FILLED);  // hand
    cv::rectangle(scene.labels, cv::Rect(g + cv::Point(60, 60), cv::Size(30, 30)), cv::Scalar(2), cv::FILLED);  // stale
    for (int id : {1, 2}) {
      SceneEntity e;
      e.id = id;
      const cv::Mat m = scene.labels == id;
      e.box = cv::boundingRect(m);
      e.mask = m(e.box).clone();
      e.area_px = cv::countNonZero(e.mask);
      e.category = id == 1 ? EntityCategory::kRobotPart : EntityCategory::kObject;
      // the object was taken where the hand is: its remembered centroid is near the grasp point
      e.centroid_camera = camera.T_robot_camera.inverse() * (h.pose.translation() + Vec3(0.02, 0, -0.02));
      scene.entities.push_back(e);
    }
  }
};

TEST(HeldObjectsTest, WhatIsBetweenThePadsOfAHoldingHandIsTheHeldObject) {
  Fixture f(2.0);
  HeldObjects held{HeldObjectConfig{}};
  held.Update(&f.scene, &f.p, f.camera, f.depth);
  EXPECT_EQ(held.held(Arm::kRight), 2);
  EXPECT_EQ(held.held(Arm::kLeft), 0);
  const SceneEntity& object = *f.scene.Find(2);
  const SceneEntity& hand = *f.scene.Find(1);
  ASSERT_TRUE(object.visible);
  // the object now holds the pixels around the grasp point, not its stale ones
  EXPECT_EQ(f.scene.labels.at<uint16_t>(cvRound(f.grasp_px.y()), cvRound(f.grasp_px.x())), 2);
  EXPECT_TRUE(object.box.contains(cv::Point(cvRound(f.grasp_px.x()), cvRound(f.grasp_px.y()))));
  EXPECT_EQ(cv::countNonZero(f.scene.labels == 2), object.area_px);
  EXPECT_LT(hand.area_px, 80 * 80);
  EXPECT_GT(hand.area_px, object.area_px);  // the fingers' and the palm's pixels farther out stay the hand's
  EXPECT_NE(std::find(object.connected_to.begin(), object.connected_to.end(), 1), object.connected_to.end());
  ASSERT_TRUE(object.centroid_robot);
  EXPECT_LT((*object.centroid_robot - f.p.hand(Arm::kRight).pose.translation()).head<2>().norm(), 0.02);
}

TEST(HeldObjectsTest, AnOpenOrEmptyHandChangesNothing) {
  Fixture f(0.0);  // the pads feel nothing
  const cv::Mat before = f.scene.labels.clone();
  HeldObjects held{HeldObjectConfig{}};
  held.Update(&f.scene, &f.p, f.camera, f.depth);
  EXPECT_EQ(held.held(Arm::kRight), 0);
  EXPECT_EQ(cv::countNonZero(before != f.scene.labels), 0);
}

}  // namespace
}  // namespace macsi::perception
