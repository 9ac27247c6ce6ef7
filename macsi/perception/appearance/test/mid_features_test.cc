#include "macsi/perception/appearance/mid_features.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

namespace macsi::appearance {
namespace {

// Four keypoints in a fixed layout, rotated by angle (radians) about the origin.
LowLevelFeatures Layout(double angle) {
  LowLevelFeatures f;
  const double pts[4][3] = {{0, 0, 0.3}, {6, 1, 1.0}, {-2, 7, 2.0}, {3, -5, -0.7}};
  for (const auto& p : pts) {
    Keypoint k;
    k.cx = static_cast<float>(p[0] * std::cos(angle) - p[1] * std::sin(angle) + 50);
    k.cy = static_cast<float>(p[0] * std::sin(angle) + p[1] * std::cos(angle) + 50);
    k.x = k.cx;
    k.y = k.cy;
    k.scale = 4;
    k.angle = static_cast<float>(p[2] + angle);
    f.keypoints.push_back(k);
  }
  f.descriptors = cv::Mat::zeros(4, 128, CV_32F);
  f.keypoint_superpixel.assign(4, -1);
  return f;
}

std::multiset<uint64_t> Keys(const std::vector<MidFeature>& m) {
  std::multiset<uint64_t> k;
  for (const MidFeature& x : m) k.insert(x.key);
  return k;
}

FeatureWords HardWords(int n) {
  FeatureWords w;
  for (int i = 0; i < n; ++i) w.keypoint.push_back({static_cast<uint32_t>(10 + i)});
  return w;
}

TEST(MidFeaturesTest, KeypointPairsAndTriplesAreRotationInvariant) {
  MidFeatureConfig cfg;
  const auto a = ComputeMidFeatures(Layout(0.0), HardWords(4), cfg);
  const auto b = ComputeMidFeatures(Layout(1.1), HardWords(4), cfg);
  // 4 keypoints × 3 neighbours pairs, 4 × C(3,2) triples
  EXPECT_EQ(std::count_if(a.begin(), a.end(), [](const MidFeature& m) { return m.kind == MidFeatureKind::kKeypointPair; }), 12);
  EXPECT_EQ(std::count_if(a.begin(), a.end(), [](const MidFeature& m) { return m.kind == MidFeatureKind::kKeypointTriple; }), 12);
  EXPECT_EQ(Keys(a), Keys(b));
}

TEST(MidFeaturesTest, KeysDependOnWordsAndGeometry) {
  MidFeatureConfig cfg;
  const auto a = ComputeMidFeatures(Layout(0.0), HardWords(4), cfg);
  FeatureWords other = HardWords(4);
  other.keypoint[2] = {99};
  const auto b = ComputeMidFeatures(Layout(0.0), other, cfg);
  EXPECT_NE(Keys(a), Keys(b));
  // flipping one keypoint's orientation changes the geometry bins of its pairs
  LowLevelFeatures flipped = Layout(0.0);
  flipped.keypoints[1].angle += 3.14159f;
  EXPECT_NE(Keys(a), Keys(ComputeMidFeatures(flipped, HardWords(4), cfg)));
}

TEST(MidFeaturesTest, SoftWordsMakeEveryCombination) {
  MidFeatureConfig cfg;
  cfg.keypoint_neighbours = 1;
  cfg.triple_neighbours = 0;
  FeatureWords w = HardWords(4);
  w.keypoint[0] = {1, 2};
  w.keypoint[1] = {3, 4, 5};
  const auto m = ComputeMidFeatures(Layout(0.0), w, cfg);
  // keypoint 0's nearest neighbour is keypoint 3 (distance 5.8) and keypoint 1's is keypoint 0
  int from0 = 0, from1 = 0;
  for (const MidFeature& x : m) {
    from0 += x.members[0] == 0;
    from1 += x.members[0] == 1;
  }
  EXPECT_EQ(from0, 2 * 1);
  EXPECT_EQ(from1, 3 * 2);
}

TEST(MidFeaturesTest, ColourPairsTrianglesAndKeypointColour) {
  LowLevelFeatures f;
  // three mutually adjacent superpixels and a fourth adjacent to the first only
  const float xy[4][2] = {{10, 10}, {20, 10}, {15, 20}, {0, 10}};
  for (const auto& p : xy) {
    Superpixel s;
    s.cx = s.x = p[0];
    s.cy = s.y = p[1];
    s.area = 50;
    f.superpixels.push_back(s);
  }
  f.superpixels[0].neighbours = {1, 2, 3};
  f.superpixels[1].neighbours = {0, 2};
  f.superpixels[2].neighbours = {0, 1};
  f.superpixels[3].neighbours = {0};
  Keypoint k;
  k.cx = k.x = 11;
  k.cy = k.y = 11;
  k.scale = 3;
  f.keypoints.push_back(k);
  f.keypoint_superpixel = {0};
  f.descriptors = cv::Mat::zeros(1, 128, CV_32F);
  FeatureWords w;
  w.keypoint = {{7}};
  w.superpixel = {{0}, {1}, {2}, {3}};
  MidFeatureConfig cfg;
  const auto m = ComputeMidFeatures(f, w, cfg);
  auto count = [&](MidFeatureKind kind) {
    return std::count_if(m.begin(), m.end(), [&](const MidFeature& x) { return x.kind == kind; });
  };
  EXPECT_EQ(count(MidFeatureKind::kColourPair), 8);    // each adjacency in both directions
  EXPECT_EQ(count(MidFeatureKind::kColourTriple), 3);  // the triangle seen from each corner
  EXPECT_EQ(count(MidFeatureKind::kKeypointColour), 1);
  EXPECT_EQ(count(MidFeatureKind::kKeypointPair), 0);  // a single keypoint has no neighbour
  for (const MidFeature& x : m)
    if (x.kind == MidFeatureKind::kKeypointColour) {
      EXPECT_EQ(x.members[0], 0);
      EXPECT_EQ(x.members[1], 1 + 0);  // superpixel 0 after the one keypoint
    }
}

}  // namespace
}  // namespace macsi::appearance
