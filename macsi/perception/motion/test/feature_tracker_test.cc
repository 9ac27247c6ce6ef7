#include "macsi/perception/motion/feature_tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "macsi/common/random.h"
#include "macsi/perception/motion/test/visp_dataset.h"

namespace macsi::perception {
namespace {

cv::Mat Texture(cv::Size size, uint64_t seed) {
  Rng rng(seed);
  cv::Mat small(size.height / 4, size.width / 4, CV_8U);
  for (int v = 0; v < small.rows; ++v)
    for (int u = 0; u < small.cols; ++u) small.at<uint8_t>(v, u) = static_cast<uint8_t>(rng.UniformInt(256));
  cv::Mat big;
  cv::resize(small, big, size, 0, 0, cv::INTER_CUBIC);
  cv::GaussianBlur(big, big, cv::Size(3, 3), 0.8);
  return big;
}

cv::Mat Shifted(const cv::Mat& img, double dx, double dy) {
  cv::Mat m = (cv::Mat_<double>(2, 3) << 1, 0, dx, 0, 1, dy);
  cv::Mat out;
  cv::warpAffine(img, out, m, img.size(), cv::INTER_CUBIC, cv::BORDER_REFLECT);
  return out;
}

TEST(FeatureTrackerTest, FollowsASubpixelTranslation) {
  const cv::Mat a = Texture({320, 240}, 1);
  FeatureTracker tracker{FeatureTrackerConfig{}};
  tracker.Track(a);
  ASSERT_GT(tracker.Seed(cv::Mat(a.size(), CV_8U, cv::Scalar(255)), cv::Mat(), 200), 100);
  std::vector<cv::Point2f> start;
  for (const auto& t : tracker.tracks()) start.push_back(t.position);
  const double dx = 2.3, dy = -1.7;
  tracker.Track(Shifted(a, dx, dy));
  int good = 0;
  for (const auto& t : tracker.tracks()) {
    const cv::Point2f d = t.position - t.history.front();
    good += std::hypot(d.x - dx, d.y - dy) < 0.1;
    EXPECT_EQ(t.history.size(), 2u);
  }
  EXPECT_GT(good, 0.9 * tracker.tracks().size());
  EXPECT_GT(tracker.tracks().size(), 0.8 * start.size());
}

TEST(FeatureTrackerTest, ForwardBackwardCheckDropsFeaturesThatLoseTheirPatch) {
  const cv::Mat a = Texture({320, 240}, 2);
  FeatureTracker tracker{FeatureTrackerConfig{}};
  tracker.Track(a);
  tracker.Seed(cv::Mat(a.size(), CV_8U, cv::Scalar(255)), cv::Mat(), 300);
  const size_t before = tracker.tracks().size();
  // the right half is replaced by another texture: its features have nothing to follow
  cv::Mat b = a.clone();
  Texture({320, 240}, 99)(cv::Rect(160, 0, 160, 240)).copyTo(b(cv::Rect(160, 0, 160, 240)));
  tracker.Track(b);
  int right = 0;
  for (const auto& t : tracker.tracks()) right += t.position.x > 175;
  EXPECT_LT(right, 0.1 * before);
  EXPECT_GT(tracker.tracks().size(), 0.35 * before);
}

TEST(FeatureTrackerTest, SeedingRespectsMaskOwnersAndSpacing) {
  const cv::Mat a = Texture({320, 240}, 3);
  FeatureTrackerConfig cfg;
  cfg.min_distance_px = 8;
  FeatureTracker tracker(cfg);
  tracker.Track(a);
  cv::Mat mask = cv::Mat::zeros(a.size(), CV_8U);
  mask(cv::Rect(50, 50, 100, 80)).setTo(255);
  cv::Mat owners(a.size(), CV_32S, cv::Scalar(0));
  owners(cv::Rect(50, 50, 50, 80)).setTo(7);
  ASSERT_GT(tracker.Seed(mask, owners, 100), 20);
  for (const auto& t : tracker.tracks()) {
    EXPECT_TRUE(cv::Rect(50, 50, 100, 80).contains(cv::Point(cvRound(t.position.x), cvRound(t.position.y))));
    EXPECT_EQ(t.owner, t.position.x < 99.5 ? 7 : 0) << t.position;
  }
  // a second seeding of the same region adds nothing near the existing tracks
  const size_t n = tracker.tracks().size();
  tracker.Seed(mask, owners, 100);
  for (size_t i = n; i < tracker.tracks().size(); ++i)
    for (size_t j = 0; j < n; ++j) {
      const cv::Point2f d = tracker.tracks()[i].position - tracker.tracks()[j].position;
      EXPECT_GE(std::sqrt(d.dot(d)), 7.5);
    }
  std::set<int> ids;
  for (const auto& t : tracker.tracks()) EXPECT_TRUE(ids.insert(t.id).second);
}

// Real data with exact ground truth: visp-images-data Castle-simu (rendered castle, known camera
// poses and depth). The ground-truth flow of a feature at x in frame k is the projection in frame
// k+1 of its 3-D point (depth registered to the colour camera, moved by the known poses). The
// depth camera's offset (colour_T_depth = +5 cm along x) is confirmed by this check: with the
// opposite sign or none the median error grows above 1 px.
TEST(FeatureTrackerTest, CastleSimuTracksMatchTheGroundTruthFlow) {
  const auto dir = testing::VispMbtDepthDir();
  if (!dir) GTEST_SKIP() << "visp-images-data is not installed (apt install visp-images-data)";
  FeatureTracker tracker{FeatureTrackerConfig{}};
  testing::CastleSimuFrame prev = testing::ReadCastleSimu(*dir, 1);
  const CameraIntrinsics& k = prev.frame.camera.intrinsics;
  cv::Mat gray;
  cv::cvtColor(prev.frame.bgr, gray, cv::COLOR_BGR2GRAY);
  tracker.Track(gray);
  const cv::Mat all(gray.size(), CV_8U, cv::Scalar(255));
  tracker.Seed(all, cv::Mat(), 600);
  std::vector<double> epe;
  int alive_long = 0;
  for (int i = 2; i <= 40; ++i) {
    testing::CastleSimuFrame cur = testing::ReadCastleSimu(*dir, i);
    // where each tracked feature should go, from its depth and the two poses
    std::map<int, cv::Point2f> expected;
    const Pose motion = cur.cMo * prev.cMo.inverse();  // previous camera -> current camera
    for (const auto& t : tracker.tracks()) {
      const int u = cvRound(t.position.x), v = cvRound(t.position.y);
      const float z = prev.frame.depth.at<float>(v, u);
      if (!(z > 0)) continue;
      // skip features on depth discontinuities, where the registered depth is ambiguous
      float zmin = z, zmax = z;
      for (int dv = -2; dv <= 2; ++dv)
        for (int du = -2; du <= 2; ++du) {
          const float zz = prev.frame.depth.at<float>(std::clamp(v + dv, 0, 479), std::clamp(u + du, 0, 639));
          if (!(zz > 0)) zmax = 1e9f;
          zmin = std::min(zmin, zz);
          zmax = std::max(zmax, zz);
        }
      if (zmax - zmin > 0.01f) continue;
      const Vec3 p = motion * k.BackProject(t.position.x, t.position.y, z);
      const Vec2 x = k.Project(p);
      expected[t.id] = cv::Point2f(static_cast<float>(x.x()), static_cast<float>(x.y()));
    }
    cv::cvtColor(cur.frame.bgr, gray, cv::COLOR_BGR2GRAY);
    tracker.Track(gray);
    for (const auto& t : tracker.tracks()) {
      auto it = expected.find(t.id);
      if (it == expected.end()) continue;
      const cv::Point2f d = t.position - it->second;
      epe.push_back(std::sqrt(d.dot(d)));
      alive_long += t.age >= 10;
    }
    tracker.Seed(all, cv::Mat(), 600);
    prev = std::move(cur);
  }
  ASSERT_GT(epe.size(), 1000u);
  std::sort(epe.begin(), epe.end());
  const double median = epe[epe.size() / 2], p90 = epe[epe.size() * 9 / 10];
  std::printf("[Castle-simu] %zu feature displacements over 39 frame pairs: median end-point error "
              "%.3f px, 90th percentile %.3f px\n", epe.size(), median, p90);
  EXPECT_LE(median, 0.5);
  EXPECT_GT(alive_long, 500) << "features should survive many frames";
}

}  // namespace
}  // namespace macsi::perception
