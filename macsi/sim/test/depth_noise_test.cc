#include "macsi/sim/depth_noise.h"

#include <cmath>

#include <gtest/gtest.h>

namespace macsi::sim {
namespace {

TEST(DepthNoiseTest, NoiseGrowsWithRangeAndIsQuantised) {
  auto stddev_at = [](float z) {
    cv::Mat d(200, 200, CV_32F, cv::Scalar(z));
    ApplyDepthNoise(d, 570, 1);
    cv::Scalar mean, sd;
    cv::meanStdDev(d, mean, sd, d > 0);
    return std::pair<double, double>(mean[0], sd[0]);
  };
  auto [m1, s1] = stddev_at(0.8f);
  auto [m2, s2] = stddev_at(2.5f);
  EXPECT_NEAR(m1, 0.8, 0.002);
  EXPECT_NEAR(m2, 2.5, 0.01);
  EXPECT_GT(s2, 3 * s1);
  EXPECT_GT(s1, 0.0005);
  EXPECT_LT(s1, 0.004);
}

TEST(DepthNoiseTest, DeterministicAndOutOfRangeDropped) {
  cv::Mat a(50, 50, CV_32F, cv::Scalar(1.0f)), b;
  a(cv::Rect(0, 0, 10, 10)).setTo(0.2f);  // nearer than the sensor's minimum range
  b = a.clone();
  ApplyDepthNoise(a, 570, 42);
  ApplyDepthNoise(b, 570, 42);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_EQ(cv::countNonZero(a(cv::Rect(0, 0, 10, 10))), 0);
}

TEST(DepthNoiseTest, HolesAppearOnTheFarSideOfDepthEdges) {
  cv::Mat d(100, 100, CV_32F, cv::Scalar(1.0f));
  d(cv::Rect(40, 0, 20, 100)).setTo(0.8f);  // a near bar in front of a far wall
  DepthNoiseConfig c;
  c.random_drop_probability = 0;
  ApplyDepthNoise(d, 570, 3, c);
  int far_edge_holes = 0, interior_holes = 0;
  for (int r = 0; r < 100; ++r) {
    far_edge_holes += d.at<float>(r, 39) == 0;
    interior_holes += d.at<float>(r, 20) == 0 || d.at<float>(r, 50) == 0;
  }
  EXPECT_GT(far_edge_holes, 30);
  EXPECT_EQ(interior_holes, 0);
}

}  // namespace
}  // namespace macsi::sim
