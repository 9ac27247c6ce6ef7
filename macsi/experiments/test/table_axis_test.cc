#include "macsi/experiments/table_axis.h"

#include <cmath>

#include <gtest/gtest.h>

namespace macsi::experiments {
namespace {

// Points of a w × l rectangle on the table whose long side makes `yaw` with +x.
std::vector<Vec3> Rectangle(double l, double w, double yaw) {
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw).toRotationMatrix();
  std::vector<Vec3> points;
  for (double u = -l / 2; u <= l / 2 + 1e-9; u += l / 20)
    for (double v = -w / 2; v <= w / 2 + 1e-9; v += w / 10) {
      const Eigen::Vector2d p = R * Eigen::Vector2d(u, v) + Eigen::Vector2d(0.4, -0.1);
      points.emplace_back(p.x(), p.y(), 0.02 + 0.1 * u);  // z does not count
    }
  return points;
}

TEST(TableAxisTest, IsTheLongSideAgainstThePushDirection) {
  // long side along +x: the push (+y) hits it on its long side
  const std::optional<TableAxis> side = TableAxisOf(Rectangle(0.16, 0.07, 0));
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->to_push_deg, 90, 1e-6);
  EXPECT_NEAR(side->elongation, 0.16 / 0.07, 0.1);
  // long side along y: pushed end-on, whichever way it faces
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, M_PI / 2))->to_push_deg, 0, 1e-6);
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, -M_PI / 2))->to_push_deg, 0, 1e-6);
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, M_PI / 6))->to_push_deg, 60, 1e-6);
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, M_PI - M_PI / 6))->to_push_deg, 60, 1e-6);
  // a square has no preferred direction
  EXPECT_NEAR(TableAxisOf(Rectangle(0.1, 0.1, 0.4))->elongation, 1, 0.06);  // the grid's spacing differs
  // a line is as elongated as it gets, and still finite
  const std::optional<TableAxis> line = TableAxisOf({Vec3(0, 0, 0), Vec3(0, 0.1, 0), Vec3(0, 0.2, 0)});
  ASSERT_TRUE(line);
  EXPECT_NEAR(line->to_push_deg, 0, 1e-6);
  EXPECT_TRUE(std::isfinite(line->elongation));
  EXPECT_GT(line->elongation, 1e3);
  EXPECT_FALSE(TableAxisOf({Vec3(0, 0, 0), Vec3(0, 0, 1)}));
  EXPECT_FALSE(TableAxisOf({Vec3(0.1, 0.2, 0), Vec3(0.1, 0.2, 0), Vec3(0.1, 0.2, 0.3)}));
}

TEST(TableAxisTest, HeadingRunsFromXTowardsYAndTheGraspClosesAcrossIt) {
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, 0))->heading_rad, 0, 1e-9);
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, M_PI / 6))->heading_rad, M_PI / 6, 1e-9);
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, -M_PI / 3))->heading_rad, -M_PI / 3, 1e-9);
  // an axis has no front: a heading of 150° is one of −30°
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, 5 * M_PI / 6))->heading_rad, -M_PI / 6, 1e-9);
  EXPECT_NEAR(TableAxisOf(Rectangle(0.16, 0.07, M_PI / 2))->heading_rad, M_PI / 2, 1e-9);

  // yaw 0 closes the pads along y: across a plate lying along x
  EXPECT_NEAR(GraspYawAcross(TableAxisOf(Rectangle(0.15, 0.05, 0))), 0, 1e-9);
  // the same plate turned by 60°: the pads turn with it
  EXPECT_NEAR(GraspYawAcross(TableAxisOf(Rectangle(0.15, 0.05, M_PI / 3))), M_PI / 3, 1e-9);
  // no axis worth aiming at: the default grasp
  EXPECT_EQ(GraspYawAcross(TableAxisOf(Rectangle(0.1, 0.1, 0.7))), 0);
  EXPECT_EQ(GraspYawAcross(std::nullopt), 0);
}

}  // namespace
}  // namespace macsi::experiments
