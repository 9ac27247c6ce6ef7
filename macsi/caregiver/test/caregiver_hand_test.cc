// The caregiver's hand: minimum-jerk motion, the contact-gated attachment, release and settling,
// and what the hand knows of shapes and of the sensor's view.
#include "macsi/sim/caregiver_hand.h"

#include <cmath>

#include <gtest/gtest.h>

#include "macsi/caregiver/test/test_util.h"
#include "macsi/sim/ground_truth.h"
#include "macsi/sim/internal/mujoco_access.h"

namespace macsi::sim {
namespace {

using caregiver::testing::TableWorld;
using caregiver::testing::TruePose;

Pose At(double x, double y, double z, double yaw = 0) {
  Pose T = Pose::Identity();
  T.translation() = Vec3(x, y, z);
  T.linear() = YawQuat(yaw).toRotationMatrix();
  return T;
}

void RunUntilIdle(World& w, CaregiverHand& hand, double limit_s = 20) {
  const double end = w.time() + limit_s;
  while (hand.busy() && w.time() < end) w.Step(5);
  ASSERT_FALSE(hand.busy()) << "the hand's motion did not end";
}

TEST(MinimumJerkTest, StartsAndEndsAtRestAndIsSymmetric) {
  EXPECT_DOUBLE_EQ(MinimumJerk(0), 0);
  EXPECT_DOUBLE_EQ(MinimumJerk(1), 1);
  EXPECT_NEAR(MinimumJerk(0.5), 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(MinimumJerk(-1), 0);
  EXPECT_DOUBLE_EQ(MinimumJerk(2), 1);
  const double h = 1e-4;
  EXPECT_NEAR((MinimumJerk(h) - MinimumJerk(0)) / h, 0, 1e-6);       // zero start velocity
  EXPECT_NEAR((MinimumJerk(1) - MinimumJerk(1 - h)) / h, 0, 1e-6);   // zero end velocity
  EXPECT_NEAR((MinimumJerk(0.5 + h) - MinimumJerk(0.5 - h)) / (2 * h), 1.875, 1e-6);  // peak speed
  for (double t = 0; t < 1; t += 0.01) EXPECT_LE(MinimumJerk(t), MinimumJerk(t + 0.01));
  EXPECT_NEAR(MinimumJerk(0.3) + MinimumJerk(0.7), 1, 1e-12);
}

TEST(CaregiverHandTest, MovesAlongAMinimumJerkPath) {
  auto w = TableWorld("red_bear", "sitting", 0);
  CaregiverHand hand(*w);
  const Pose start = hand.pose();
  const Pose target = At(0.9, 0.2, 0.45, 0.3);
  hand.MoveTo(target, 1.0);
  w->StepFor(0.5);
  const Vec3 mid = 0.5 * (start.translation() + target.translation());
  EXPECT_LT((hand.pose().translation() - mid).norm(), 0.003);
  w->StepFor(0.52);
  EXPECT_FALSE(hand.busy());
  EXPECT_LT((hand.pose().translation() - target.translation()).norm(), 1e-9);
  EXPECT_NEAR(caregiver::testing::Angle(hand.pose().linear(), target.linear()), 0, 1e-9);
  // the mocap body follows the command
  const mjData* d = internal::MujocoAccess::data(*w);
  const mjModel* m = internal::MujocoAccess::model(*w);
  const int mocap = m->body_mocapid[mj_name2id(m, mjOBJ_BODY, "caregiver_hand")];
  EXPECT_NEAR(d->mocap_pos[3 * mocap], 0.9, 1e-9);
}

TEST(CaregiverHandTest, GraspsOnlyWhileTouching) {
  auto w = TableWorld("cubes", "standing", 0);
  CaregiverHand hand(*w);
  const CompiledObject& o = internal::MujocoAccess::objects(*w)[0];
  const mjModel* m = internal::MujocoAccess::model(*w);
  EXPECT_FALSE(hand.Touching("cubes"));
  EXPECT_FALSE(hand.Grasp("cubes")) << "grasped from the rest pose, a metre away";
  EXPECT_FALSE(m->eq_active[o.weld_caregiver]);
  EXPECT_FALSE(hand.held());

  // above the object, then down until a finger touches it
  const Aabb b = hand.ObjectBounds("cubes");
  const Vec3 top(b.centre().x(), b.centre().y(), b.hi.z());
  Pose above = At(top.x() - hand.grasp_point().x(), top.y(), top.z() + hand.finger_depth() + 0.02);
  hand.MoveTo(above, 1.5);
  RunUntilIdle(*w, hand);
  EXPECT_FALSE(hand.Grasp("cubes")) << "grasped 2 cm above the object";
  Pose below = above;
  below.translation().z() = top.z() - 0.01;
  hand.MoveUntilTouch("cubes", below, 1.0);
  RunUntilIdle(*w, hand);
  ASSERT_TRUE(hand.touched());
  EXPECT_GT(hand.pose().translation().z(), below.translation().z() + 0.005) << "did not stop on contact";
  ASSERT_TRUE(hand.Grasp("cubes"));
  EXPECT_TRUE(m->eq_active[o.weld_caregiver]);
  EXPECT_FALSE(hand.collisions_enabled());
  // the attachment holds the pose they had at the touch
  const Pose rel = hand.pose().inverse() * TruePose(*w, "cubes");
  EXPECT_LT((hand.held_relative_pose().translation() - rel.translation()).norm(), 0.002);
  EXPECT_FALSE(hand.Grasp("cubes")) << "a second grasp while holding";
}

TEST(CaregiverHandTest, HeldObjectFollowsTheHandAndSettlesAfterRelease) {
  auto w = TableWorld("red_bear", "sitting", 0.4);
  CaregiverHand hand(*w);
  const Pose start = TruePose(*w, "red_bear");
  const Aabb b = hand.ObjectBounds("red_bear");
  Pose above = At(b.centre().x() - hand.grasp_point().x(), b.centre().y(), b.hi.z() + hand.finger_depth() + 0.015);
  hand.MoveTo(above, 1.2);
  Pose deep = above;
  deep.translation().z() = b.hi.z();
  hand.MoveUntilTouch("red_bear", deep, 1.0);
  RunUntilIdle(*w, hand);
  ASSERT_TRUE(hand.touched());
  ASSERT_TRUE(hand.Grasp("red_bear"));
  const Pose rel0 = hand.pose().inverse() * TruePose(*w, "red_bear");

  // lift 12 cm and carry 8 cm sideways: the bear keeps its place in the hand
  Pose up = hand.pose();
  up.translation() += Vec3(0, 0.08, 0.12);
  hand.MoveTo(up, 1.0);
  double worst = 0;
  while (hand.busy()) {
    w->Step(5);
    const Pose rel = hand.pose().inverse() * TruePose(*w, "red_bear");
    worst = std::max(worst, (rel.translation() - rel0.translation()).norm());
  }
  w->StepFor(0.3);
  EXPECT_LT(worst, 0.006) << "the held bear slipped in the hand";
  EXPECT_NEAR(TruePose(*w, "red_bear").translation().z() - start.translation().z(), 0.12, 0.01);

  // in-hand turn: a quarter turn about the vertical
  Pose turned = hand.held_relative_pose();
  turned.linear() = YawQuat(M_PI / 2).toRotationMatrix() * turned.linear();
  hand.MoveToTurning(hand.pose(), 1.0, turned);
  RunUntilIdle(*w, hand);
  w->StepFor(0.3);
  const Pose rel = hand.pose().inverse() * TruePose(*w, "red_bear");
  EXPECT_LT(caregiver::testing::Angle(rel.linear(), turned.linear()), 0.03);

  // down to 5 mm above the table and let go: it lands and rests, the hand gets its collisions
  // back once it is away
  Pose down = hand.pose();
  down.translation().z() -= TruePose(*w, "red_bear").translation().z() - start.translation().z() - 0.005;
  hand.MoveTo(down, 1.0);
  RunUntilIdle(*w, hand);
  hand.Release();
  EXPECT_FALSE(hand.held());
  const mjModel* m = internal::MujocoAccess::model(*w);
  EXPECT_FALSE(m->eq_active[internal::MujocoAccess::objects(*w)[0].weld_caregiver]);
  Pose away = hand.pose();
  away.translation().z() += 0.15;
  hand.MoveTo(away, 0.8);
  RunUntilIdle(*w, hand);
  w->StepFor(1.0);
  EXPECT_TRUE(hand.collisions_enabled());
  const auto s = ground_truth::ObjectStateOf(*w, "red_bear");
  EXPECT_LT(s.max_body_speed, 0.002);
  EXPECT_LT(ground_truth::LowestPointAboveTable(*w, "red_bear"), 0.01);
  EXPECT_LT(caregiver::testing::UpChange(s.pose.linear(), start.linear()), 0.1) << "still sitting";
}

TEST(CaregiverHandTest, KnowsWhetherTheSensorSeesIt) {
  auto w = TableWorld("red_bear", "sitting", 0);
  CaregiverHand hand(*w);
  const CameraModel cam = w->Camera(kOverheadCamera);
  EXPECT_FALSE(hand.InView(cam)) << "the rest pose is out of view";
  EXPECT_TRUE(caregiver::testing::NoHandPixels(*w));
  hand.MoveTo(At(0.4, 0.0, 0.3), 1.0);
  RunUntilIdle(*w, hand);
  EXPECT_TRUE(hand.InView(cam));
  EXPECT_FALSE(caregiver::testing::NoHandPixels(*w));
  // just beyond the far edge of the view
  hand.MoveTo(At(1.05, 0.0, 0.35), 1.0);
  RunUntilIdle(*w, hand);
  EXPECT_EQ(hand.InView(cam), !caregiver::testing::NoHandPixels(*w));
}

TEST(CaregiverHandTest, ObjectBoundsFollowTheShape) {
  auto w = TableWorld("cubes", "standing", 0);
  CaregiverHand hand(*w);
  // canonical pose: four 5 cm cubes in an L, x in [-0.075, 0.075], z in [0, 0.1]
  const Aabb b = hand.ObjectBoundsAt("cubes", Pose::Identity());
  EXPECT_NEAR(b.lo.x(), -0.075, 1e-6);
  EXPECT_NEAR(b.hi.x(), 0.075, 1e-6);
  EXPECT_NEAR(b.lo.y(), -0.025, 1e-6);
  EXPECT_NEAR(b.lo.z(), 0.0, 1e-6);
  EXPECT_NEAR(b.hi.z(), 0.1, 1e-6);
  // on the table now: resting on z = 0
  const Aabb now = hand.ObjectBounds("cubes");
  EXPECT_NEAR(now.lo.z(), 0.0, 0.002);
  EXPECT_NEAR(now.centre().x(), 0.36, 0.01);
  EXPECT_FALSE(hand.RobotBounds().empty());
}

}  // namespace
}  // namespace macsi::sim
