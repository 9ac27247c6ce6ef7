// Minimum-jerk profiles and hand orientations of the body interface.
#include <cmath>

#include <gtest/gtest.h>

#include "macsi/body/robot_body.h"

namespace macsi::body {
namespace {

TEST(MinimumJerkTest, StartsAndEndsAtRestAndIsSymmetric) {
  EXPECT_DOUBLE_EQ(MinimumJerk(0), 0);
  EXPECT_DOUBLE_EQ(MinimumJerk(1), 1);
  EXPECT_DOUBLE_EQ(MinimumJerk(-1), 0);
  EXPECT_DOUBLE_EQ(MinimumJerk(2), 1);
  EXPECT_NEAR(MinimumJerk(0.5), 0.5, 1e-12);
  EXPECT_NEAR(MinimumJerk(0.3) + MinimumJerk(0.7), 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(MinimumJerkRate(0), 0);
  EXPECT_DOUBLE_EQ(MinimumJerkRate(1), 0);
  EXPECT_NEAR(MinimumJerkRate(0.5), 1.875, 1e-12);  // peak speed: 1.875 x the mean
  // the rate is the derivative of the profile
  const double h = 1e-6;
  for (double t : {0.1, 0.35, 0.8})
    EXPECT_NEAR((MinimumJerk(t + h) - MinimumJerk(t - h)) / (2 * h), MinimumJerkRate(t), 1e-6);
}

TEST(TopDownHandOrientationTest, FingersDownPadsClosingAtYaw) {
  for (double yaw : {0.0, 0.7, -1.2}) {
    const Mat3 R = TopDownHandOrientation(yaw).toRotationMatrix();
    EXPECT_NEAR((R.col(0) - Vec3(0, 0, -1)).norm(), 0, 1e-12);
    EXPECT_NEAR((R.col(1) - Vec3(-std::sin(yaw), std::cos(yaw), 0)).norm(), 0, 1e-12);
    EXPECT_NEAR(R.determinant(), 1, 1e-12);
  }
}

}  // namespace
}  // namespace macsi::body
