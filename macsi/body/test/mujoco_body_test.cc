// The simulated body: its controller moves the robot only through its joints, smoothly and within
// limits; its senses report the hand's pose and the external force at the wrist.
#include <cmath>

#include <gtest/gtest.h>

#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/sim/internal/mujoco_access.h"
#include "macsi/sim/world.h"

namespace macsi::body {
namespace {

using sim::internal::MujocoAccess;

std::unique_ptr<sim::World> EmptyWorld() {
  static const sim::ObjectCatalogue* cat = new sim::ObjectCatalogue(sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir()));
  sim::SceneSpec scene;
  scene.camera.noise = false;
  return sim::World::Create(scene, *cat);
}

Pose TopDown(const Vec3& p, double yaw = 0) {
  Pose T = Pose::Identity();
  T.linear() = TopDownHandOrientation(yaw).toRotationMatrix() *
               Eigen::AngleAxisd(-0.35, Vec3::UnitY()).toRotationMatrix();  // fingers leaning forward a little
  T.translation() = p;
  return T;
}

TEST(MujocoBodyTest, HoldsItsPostureAgainstGravity) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  body.Advance(0.3);
  const Proprioception a = body.Sense();
  body.Advance(1.0);
  const Proprioception b = body.Sense();
  for (int arm = 0; arm < 2; ++arm)
    EXPECT_LT((a.hands[arm].pose.translation() - b.hands[arm].pose.translation()).norm(), 0.001);
  ASSERT_EQ(b.q.size(), 20u);
  ASSERT_EQ(b.joint_names.size(), 20u);
  EXPECT_EQ(b.joint_names[0], "torso_yaw");
  EXPECT_NEAR(b.time_s, world->time(), 1e-12);
  // the home posture, hands open and still
  const std::vector<double> home = body.HomePosture();
  for (int i = 0; i < 20; ++i) {
    if (i != 11 && i != 19) {
      EXPECT_NEAR(b.q[i], home[i], 0.02) << body.joints()[i].name;
    }
  }
  EXPECT_LT(b.hands[0].linear_velocity.norm(), 0.01);  // m/s: a residual tremor of the PD loop
  EXPECT_NEAR(b.hands[0].finger_aperture, home[11] / 0.06, 0.02);
}

TEST(MujocoBodyTest, ReachesACartesianTargetSmoothlyWithinLimits) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  const Pose target = TopDown(Vec3(0.36, -0.12, 0.12));
  ASSERT_TRUE(body.CheckReach(Arm::kRight, target).reachable);
  body.MoveHand(Arm::kRight, target, 1.2);
  // watch every control period: joints inside their limits, no jumps (no teleporting)
  Proprioception prev = body.Sense();
  double max_joint_step = 0, max_hand_speed = 0;
  while (body.IsMoving(Arm::kRight)) {
    body.Advance(0.01);
    const Proprioception p = body.Sense();
    for (size_t i = 0; i < p.q.size(); ++i) {
      EXPECT_GE(p.q[i], body.joints()[i].lower - 0.01) << body.joints()[i].name;
      EXPECT_LE(p.q[i], body.joints()[i].upper + 0.01) << body.joints()[i].name;
      max_joint_step = std::max(max_joint_step, std::fabs(p.q[i] - prev.q[i]));
    }
    max_hand_speed = std::max(max_hand_speed, p.hand(Arm::kRight).linear_velocity.norm());
    prev = p;
  }
  body.Advance(0.2);
  const Pose reached = body.Sense().hand(Arm::kRight).pose;
  EXPECT_LT((reached.translation() - target.translation()).norm(), 0.006);
  EXPECT_LT(Eigen::AngleAxisd(reached.linear() * target.linear().transpose()).angle(), 0.05);
  EXPECT_LT(max_joint_step, 0.06) << "rad in 10 ms";
  EXPECT_LT(max_hand_speed, 1.0);
  EXPECT_GT(max_hand_speed, 0.1);
  // the reference it was commanded
  EXPECT_LT((body.HandReference(Arm::kRight).translation() - target.translation()).norm(), 0.003);
}

TEST(MujocoBodyTest, OutOfReachTargetsAreReportedAsSuch) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  const ReachCheck far = body.CheckReach(Arm::kRight, TopDown(Vec3(0.9, -0.1, 0.1)));
  EXPECT_FALSE(far.reachable);
  EXPECT_GT(far.position_error_m, 0.2);
  const ReachCheck near = body.CheckReach(Arm::kRight, TopDown(Vec3(0.34, -0.15, 0.08)));
  EXPECT_TRUE(near.reachable);
  EXPECT_LT(near.position_error_m, 0.01);
  // the closing-axis constraint leaves the lean free: it reaches more
  Pose high = TopDown(Vec3(0.30, -0.05, 0.25), 0.3);
  EXPECT_LE(body.CheckReach(Arm::kRight, high, HandConstraint::kClosingAxis).position_error_m,
            body.CheckReach(Arm::kRight, high, HandConstraint::kPose).position_error_m + 1e-6);
}

TEST(MujocoBodyTest, WristForceIsTheExternalForceOnTheHand) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  // at rest and while moving freely: no external force (the hand's weight and inertia removed)
  body.Advance(0.3);
  EXPECT_LT(body.Sense().hand(Arm::kLeft).wrist_force.norm(), 0.05);
  body.MoveHand(Arm::kLeft, TopDown(Vec3(0.34, 0.15, 0.12)), 0.8);
  double moving_max = 0;
  while (body.IsMoving(Arm::kLeft)) {
    body.Advance(0.01);
    moving_max = std::max(moving_max, body.Sense().hand(Arm::kLeft).wrist_force.norm());
  }
  EXPECT_LT(moving_max, 0.5);
  // a known push on the hand: the sensor reports it (robot frame)
  const mjModel* m = MujocoAccess::model(*world);
  const int hand = mj_name2id(m, mjOBJ_BODY, "l_hand");
  const Vec3 push(1.5, -2.0, 3.0);
  MujocoAccess::AddPreStepHook(*world, [&](const mjModel*, mjData* d) {
    for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * hand + k] = push[k];
  });
  body.Advance(0.5);
  const Vec3 f = body.Sense().hand(Arm::kLeft).wrist_force;
  EXPECT_LT((f - push).norm(), 0.15) << f.transpose();
}

TEST(MujocoBodyTest, FingersCloseAndOpen) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  body.SetAperture(Arm::kRight, 0.0, 0.3);
  body.Advance(0.6);
  const HandState closed = body.Sense().hand(Arm::kRight);
  EXPECT_LT(closed.finger_aperture, 0.02);
  EXPECT_LT(closed.finger_touch_left + closed.finger_touch_right, 0.01) << "nothing between the pads";
  body.SetAperture(Arm::kRight, 1.0, 0.3);
  body.Advance(0.6);
  EXPECT_GT(body.Sense().hand(Arm::kRight).finger_aperture, 0.97);
}

TEST(MujocoBodyTest, LooksAtAPoint) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  for (const Vec3& p : {Vec3(0.35, -0.15, 0.0), Vec3(0.45, 0.2, 0.05)}) {
    body.LookAt(p, 0.5);
    body.Advance(0.8);
    const Pose cam = body.HeadCameraPose();
    const Vec3 axis = cam.linear().col(2);  // optical axis
    const Vec3 to = (p - cam.translation()).normalized();
    EXPECT_LT(std::acos(std::min(1.0, axis.dot(to))), 0.05) << p.transpose();
    // the world's camera agrees with the body's kinematics
    EXPECT_LT((world->Camera(sim::kHeadCamera).T_robot_camera.translation() - cam.translation()).norm(), 1e-3);
  }
}

TEST(MujocoBodyTest, JointMotionsAndIndices) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  EXPECT_EQ(body.JointIndex("r_elbow"), 15);
  EXPECT_THROW(body.JointIndex("tail"), Error);
  EXPECT_EQ(body.ArmJoints(Arm::kLeft).front(), 4);
  EXPECT_THROW(body.MoveJoints({15}, {-1.0, 0.0}, 1.0), Error);
  body.MoveJoints({15}, {-5.0}, 0.8);  // clipped to the limit
  body.Advance(1.2);
  EXPECT_NEAR(body.Sense().q[15], body.joints()[15].lower, 0.05);
}

TEST(MujocoBodyTest, VelocityMotionMovesAtTheCommandedSpeed) {
  auto world = EmptyWorld();
  MujocoBody body(*world);
  const Pose start = TopDown(Vec3(0.34, -0.2, 0.10));
  body.MoveHand(Arm::kRight, start, 1.0);
  body.Advance(1.3);
  body.MoveHandVelocity(Arm::kRight, Vec3(0, 0.2, 0), 0.1);
  body.Advance(0.4);
  const Vec3 v = body.Sense().hand(Arm::kRight).linear_velocity;
  EXPECT_NEAR(v.y(), 0.2, 0.04) << v.transpose();
  EXPECT_LT(std::hypot(v.x(), v.z()), 0.05);
  body.MoveHandVelocity(Arm::kRight, Vec3::Zero(), 0.1);
  body.Advance(0.6);  // the ramp down, then the PD loop's lag catching up
  EXPECT_FALSE(body.IsMoving(Arm::kRight));
  EXPECT_LT(body.Sense().hand(Arm::kRight).linear_velocity.norm(), 0.02);
}

}  // namespace
}  // namespace macsi::body
