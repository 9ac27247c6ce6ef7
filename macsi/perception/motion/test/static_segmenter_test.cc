#include "macsi/perception/motion/static_segmenter.h"

#include <cstdlib>
#include <map>
#include <set>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "macsi/perception/motion/synthetic_scene.h"
#include "macsi/perception/motion/test/visp_dataset.h"
#include "macsi/perception/motion/workspace.h"

namespace macsi::perception {
namespace {

double IoU(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b), uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0;
}

// Best IoU of any segment with the ground-truth mask, and which segment.
std::pair<double, int> BestMatch(const std::vector<StaticSegment>& segs, const cv::Mat& truth) {
  double best = 0;
  int idx = -1;
  for (int i = 0; i < static_cast<int>(segs.size()); ++i) {
    const double iou = IoU(segs[i].mask, truth);
    if (iou > best) {
      best = iou;
      idx = i;
    }
  }
  return {best, idx};
}

void MaybeDump(const std::string& name, const cv::Mat& bgr, const std::vector<StaticSegment>& segs) {
  const char* dir = std::getenv("MACSI_TEST_DUMP_DIR");
  if (!dir) return;
  cv::Mat vis = bgr.clone();
  for (size_t i = 0; i < segs.size(); ++i) {
    const cv::Scalar c((i * 67) % 256, (i * 151 + 80) % 256, (i * 23 + 160) % 256);
    cv::Mat layer(bgr.size(), CV_8UC3, c);
    cv::Mat blended;
    cv::addWeighted(vis, 0.5, layer, 0.5, 0, blended);
    blended.copyTo(vis, segs[i].mask);
    cv::rectangle(vis, segs[i].box, c, 1);
  }
  cv::imwrite(std::string(dir) + "/" + name + ".png", vis);
}

struct Rendered {
  SyntheticFrame frame;
  Workspace workspace{WorkspaceConfig{}};
};

std::vector<StaticSegment> Segment(const SyntheticScene& scene, const SyntheticNoise& noise,
                                   SyntheticFrame* out, uint64_t seed = 5) {
  Rng rng(seed);
  *out = RenderSynthetic(scene, noise, &rng);
  Workspace ws{WorkspaceConfig{}};
  ws.Update(out->frame);
  EXPECT_TRUE(ws.table());
  if (!ws.table()) return {};
  return SegmentStaticScene(out->frame.bgr, out->frame.depth, out->frame.camera.intrinsics,
                            ws.table()->plane, StaticSegmenterConfig{});
}

SyntheticBody Box(double x, double y, double z_bottom, Vec3 half, uint16_t label, double yaw = 0) {
  SyntheticBody b;
  b.half_size = half;
  b.pose.linear() = YawQuat(yaw).toRotationMatrix();
  b.pose.translation() = Vec3(x, y, z_bottom + half.z());
  b.label = label;
  b.bgr = cv::Vec3b(60, 140, 200);  // all objects the same colour: geometry has to separate them
  return b;
}

SyntheticNoise Kinect() {
  SyntheticNoise n;
  n.depth_sigma_per_m2 = 0.0015;
  n.depth_step_per_m2 = 0.0028;
  n.hole_rate = 2;
  n.hole_radius_px = 3;
  n.edge_dropout = 0.3;
  n.colour_sigma = 2;
  return n;
}

// Every labelled body is found as one segment with high IoU.
void ExpectEachBodySegmented(const SyntheticFrame& f, const std::vector<StaticSegment>& segs,
                             double min_iou, const std::string& what) {
  std::map<uint16_t, int> labels;
  for (int v = 0; v < f.labels.rows; ++v)
    for (int u = 0; u < f.labels.cols; ++u)
      if (uint16_t l = f.labels.at<uint16_t>(v, u)) ++labels[l];
  std::set<int> used;
  for (const auto& [label, area] : labels) {
    const cv::Mat truth = f.labels == label;
    const auto [iou, idx] = BestMatch(segs, truth);
    EXPECT_GE(iou, min_iou) << what << ": body " << label << " (" << area << " px)";
    EXPECT_TRUE(used.insert(idx).second) << what << ": two bodies share segment " << idx;
  }
}

TEST(StaticSegmenterTest, TouchingStackedAndBorderObjectsComeOutSeparately) {
  SyntheticScene s;
  s.camera = OverheadCamera();
  s.bodies.push_back(Box(0.55, -0.05, 0, {0.04, 0.04, 0.05}, 1));            // two boxes touching
  s.bodies.push_back(Box(0.575, 0.035, 0, {0.04, 0.045, 0.035}, 2));
  s.bodies.push_back(Box(0.72, 0.2, 0, {0.06, 0.06, 0.03}, 3));              // a box with
  s.bodies.push_back(Box(0.72, 0.2, 0.06, {0.035, 0.035, 0.03}, 4, 0.5));   // another on top
  s.bodies.push_back(Box(0.36, -0.4, 0, {0.05, 0.06, 0.04}, 5));           // cut by the image border
  SyntheticFrame f;
  const auto segs = Segment(s, Kinect(), &f);
  MaybeDump("touching_stacked_border", f.frame.bgr, segs);
  ExpectEachBodySegmented(f, segs, 0.8, "kinect noise");
}

TEST(StaticSegmenterTest, PartlyOccludedObjectIsSeparatedFromTheOneInFront) {
  SyntheticScene s;
  s.camera = OverheadCamera();
  s.bodies.push_back(Box(0.62, 0.0, 0, {0.04, 0.08, 0.12}, 1));   // tall, behind
  s.bodies.push_back(Box(0.50, 0.02, 0, {0.03, 0.05, 0.05}, 2));  // in front, hides its foot
  SyntheticFrame f;
  const auto segs = Segment(s, Kinect(), &f);
  MaybeDump("occluded", f.frame.bgr, segs);
  ExpectEachBodySegmented(f, segs, 0.8, "occlusion");
}

TEST(StaticSegmenterTest, ThinFlatObjectIsFoundByColour) {
  SyntheticScene s;
  s.camera = OverheadCamera();
  SyntheticBody card = Box(0.6, 0.1, 0, {0.06, 0.045, 0.001}, 1);  // a 2 mm card
  card.bgr = cv::Vec3b(30, 40, 200);
  s.bodies.push_back(card);
  s.bodies.push_back(Box(0.55, -0.15, 0, {0.04, 0.04, 0.05}, 2));
  SyntheticFrame f;
  const auto segs = Segment(s, Kinect(), &f);
  MaybeDump("flat", f.frame.bgr, segs);
  ExpectEachBodySegmented(f, segs, 0.75, "flat card");
  const auto [iou, idx] = BestMatch(segs, f.labels == 1);
  ASSERT_GE(idx, 0);
  EXPECT_TRUE(segs[idx].flat);
}

TEST(StaticSegmenterTest, EmptyTableGivesNoSegment) {
  SyntheticScene s;
  s.camera = OverheadCamera();
  SyntheticFrame f;
  const auto segs = Segment(s, Kinect(), &f);
  EXPECT_TRUE(segs.empty()) << segs.size() << " segments, first " << (segs.empty() ? 0 : segs[0].area_px) << " px";
}

TEST(StaticSegmenterTest, CastelTowerStandingOnThePlatformIsSegmented) {
  const auto dir = testing::VispMbtDepthDir();
  if (!dir) GTEST_SKIP() << "visp-images-data is not installed (apt install visp-images-data)";
  const RgbdFrame f = testing::ReadCastel(*dir, 0);
  Workspace ws{WorkspaceConfig{}};
  ws.Update(f);
  ASSERT_TRUE(ws.table());
  const auto segs = SegmentStaticScene(f.bgr, f.depth, f.camera.intrinsics, ws.table()->plane,
                                       StaticSegmenterConfig{});
  MaybeDump("castel", f.bgr, segs);
  const cv::Mat tower = testing::ReadPolygonMask(testing::TestdataDir() / "castel_tower_polygon.txt", f.bgr.size());
  const auto [iou, idx] = BestMatch(segs, tower);
  std::printf("[castel] %zu segments; tower IoU %.3f against the hand-drawn mask\n", segs.size(), iou);
  if (const char* dump = std::getenv("MACSI_TEST_DUMP_DIR"); dump && idx >= 0) {
    cv::Mat vis = f.bgr.clone();
    vis.setTo(cv::Scalar(0, 0, 255), segs[idx].mask & ~tower);  // false positives red
    vis.setTo(cv::Scalar(255, 0, 0), tower & ~segs[idx].mask);  // misses blue
    cv::imwrite(std::string(dump) + "/castel_tower.png", vis);
  }
  EXPECT_GE(iou, 0.82);
}

}  // namespace
}  // namespace macsi::perception
