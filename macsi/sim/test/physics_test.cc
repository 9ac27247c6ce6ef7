// Physical behaviour of the catalogue: what rolls, what slides, what rests.
#include <cmath>

#include <gtest/gtest.h>

#include "macsi/sim/ground_truth.h"
#include "macsi/sim/internal/mujoco_access.h"
#include "macsi/sim/test/test_util.h"

namespace macsi::sim {
namespace {

using testing::At;
using testing::Scene;
using testing::Toys;

// Applies a horizontal force (N) at the object's centre of mass for duration seconds, then lets
// it move for settle seconds; returns the displacement of its root body.
Vec3 Push(World& world, const std::string& id, const Vec3& force, double duration = 0.05, double settle = 2.5) {
  const mjModel* m = internal::MujocoAccess::model(world);
  mjData* d = internal::MujocoAccess::data(world);
  const int body = mj_name2id(m, mjOBJ_BODY, id.c_str());
  const Vec3 start = ground_truth::ObjectStateOf(world, id).pose.translation();
  for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * body + k] = force[k];
  world.StepFor(duration);
  for (int k = 0; k < 3; ++k) d->xfrc_applied[6 * body + k] = 0;
  world.StepFor(settle);
  return ground_truth::ObjectStateOf(world, id).pose.translation() - start;
}

TEST(PhysicsTest, BallTravelsFartherThanBoxUnderTheSameImpulse) {
  auto world = World::Create(Scene({At("blue_ball", 0.4, -0.3), At("green_box", 0.6, -0.3)}), Toys());
  const Vec3 ball = Push(*world, "blue_ball", Vec3(0, 4, 0));
  const Vec3 box = Push(*world, "green_box", Vec3(0, 4, 0));
  EXPECT_GT(ball.norm(), 3 * box.norm()) << "ball " << ball.norm() << " m, box " << box.norm() << " m";
  EXPECT_GT(ball.norm(), 0.1);
  EXPECT_LT(std::fabs(ball.z()), 0.005);
}

TEST(PhysicsTest, LyingCanRollsUprightCanDoesNot) {
  // the lying can's axis is along x (rotation about x by 90 deg puts the axis along -y... so
  // yaw it 90 deg to have the axis along x, then push along y, across the axis)
  auto world = World::Create(Scene({At("red_soda_can", 0.45, -0.35, 90, "lying"),
                                    At("blue_soda_can", 0.7, -0.35, 0, "upright")}),
                             Toys());
  const Vec3 lying = Push(*world, "red_soda_can", Vec3(0, 1.2, 0));
  const Vec3 upright = Push(*world, "blue_soda_can", Vec3(0, 1.2, 0), 0.05, 2.5);
  EXPECT_GT(lying.y(), 0.15) << "lying can moved " << lying.transpose();
  EXPECT_GT(lying.y(), 2 * std::fabs(upright.y()));
}

TEST(PhysicsTest, CarRollsAlongItsWheelsNotSideways) {
  auto along = World::Create(Scene({At("yellow_car", 0.45, -0.3, 90)}), Toys());  // car's x along +y
  auto across = World::Create(Scene({At("yellow_car", 0.45, -0.3, 0)}), Toys());  // car's x along +x
  const Vec3 a = Push(*along, "yellow_car", Vec3(0, 3, 0));
  const Vec3 b = Push(*across, "yellow_car", Vec3(0, 3, 0));
  EXPECT_GT(a.y(), 3 * std::fabs(b.y())) << "along " << a.y() << " m, sideways " << b.y() << " m";
  EXPECT_GT(a.y(), 0.15);
}

// Every object, on every resting side, comes to rest on the table and keeps that side up.
class RestTest : public ::testing::TestWithParam<int> {};

TEST_P(RestTest, EveryObjectSettlesOnEachSide) {
  const int side_index = GetParam();
  std::vector<ObjectPlacement> placed;
  int k = 0;
  for (const std::string& id : Toys().ids()) {
    const ObjectSpec& spec = Toys().Get(id);
    if (side_index >= static_cast<int>(spec.sides.size())) continue;
    const int row = k % 3, col = k / 3;
    placed.push_back(At(id, 0.33 + 0.22 * row, -0.6 + 0.25 * col, 15.0 * k, spec.sides[side_index].name));
    ++k;
  }
  auto world = World::Create(Scene(placed, 11), Toys());
  const auto before = ground_truth::ObjectStates(*world);
  world->StepFor(2.0);
  const auto after = ground_truth::ObjectStates(*world);
  for (size_t i = 0; i < after.size(); ++i) {
    const ObjectSpec& spec = Toys().Get(after[i].id);
    EXPECT_LT(after[i].max_body_speed, 0.001) << after[i].id << " on side " << spec.sides[side_index].name;
    EXPECT_LT((after[i].pose.translation() - before[i].pose.translation()).norm(), 0.003) << after[i].id;
    // the side placed is the side it rests on: its up axis barely moved since placement
    const Vec3 up_placed = before[i].pose.linear().transpose() * Vec3::UnitZ();
    const Vec3 up_now = after[i].pose.linear().transpose() * Vec3::UnitZ();
    if (!spec.sides[side_index].random_orientation) {
      EXPECT_GT(up_placed.dot(up_now), std::cos(10 * M_PI / 180)) << after[i].id << " rolled off side "
                                                                  << spec.sides[side_index].name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Sides, RestTest, ::testing::Values(0, 1, 2, 3));

TEST(PhysicsTest, EverySideSettlesFromPlacement) {
  // the placement itself (1 mm above the table, then the world's settling time) leaves each
  // object on the side it was asked for
  for (const std::string& id : Toys().ids()) {
    const ObjectSpec& spec = Toys().Get(id);
    for (const RestingSide& side : spec.sides) {
      if (side.random_orientation) continue;
      auto world = World::Create(Scene({At(id, 0.45, 0.0, 30, side.name)}), Toys());
      const Pose p = ground_truth::ObjectStateOf(*world, id).pose;
      const Vec3 want_up = side.rotation.inverse() * Vec3::UnitZ();
      const Vec3 up = p.linear().transpose() * Vec3::UnitZ();
      EXPECT_GT(up.dot(want_up), std::cos(12 * M_PI / 180)) << id << " asked " << side.name;
    }
  }
}

}  // namespace
}  // namespace macsi::sim
