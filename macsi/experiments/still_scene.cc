#include "macsi/experiments/still_scene.h"

#include <algorithm>
#include <cstdio>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "macsi/common/error.h"

namespace macsi::experiments {

namespace {

// Mean 3-D point (camera frame) of the mask's pixels with depth.
std::optional<Vec3> MaskCentroid(const cv::Mat& mask, const RgbdFrame& frame) {
  Vec3 sum = Vec3::Zero();
  long n = 0;
  const CameraIntrinsics& k = frame.camera.intrinsics;
  for (int r = 0; r < mask.rows; ++r) {
    const uint8_t* m = mask.ptr<uint8_t>(r);
    const float* z = frame.depth.ptr<float>(r);
    for (int c = 0; c < mask.cols; ++c)
      if (m[c] && z[c] > 0) {
        sum += k.BackProject(c, r, z[c]);
        ++n;
      }
  }
  if (n == 0) return std::nullopt;
  return sum / static_cast<double>(n);
}

// Groups segments whose masks come within gap pixels of each other (union-find over pairs).
std::vector<perception::StaticSegment> MergeTouching(const std::vector<perception::StaticSegment>& in,
                                                     const RgbdFrame& frame, int gap) {
  if (gap <= 0 || in.size() < 2) return in;
  const int n = static_cast<int>(in.size());
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto find = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<cv::Mat> masks;
  std::vector<cv::Rect> boxes;
  for (const perception::StaticSegment& s : in) {
    masks.push_back(s.mask);
    boxes.push_back(s.box);
  }
  const MaskProximity near(std::move(masks), std::move(boxes), gap);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (near.Touch(i, j)) parent[find(j)] = find(i);
  std::vector<perception::StaticSegment> out;
  std::vector<int> slot(n, -1);
  for (int i = 0; i < n; ++i) {
    const int r = find(i);
    if (slot[r] < 0) {
      slot[r] = static_cast<int>(out.size());
      out.push_back(in[i]);
      out.back().mask = in[i].mask.clone();
      continue;
    }
    perception::StaticSegment& m = out[slot[r]];
    m.mask |= in[i].mask;
    m.box |= in[i].box;
    m.area_px += in[i].area_px;
    m.max_height_m = std::max(m.max_height_m, in[i].max_height_m);
    m.flat = m.flat && in[i].flat;
    m.touches_border = m.touches_border || in[i].touches_border;
  }
  for (auto& m : out)
    if (out.size() < in.size()) m.centroid_camera = MaskCentroid(m.mask, frame);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.area_px > b.area_px; });
  return out;
}

}  // namespace

MaskProximity::MaskProximity(std::vector<cv::Mat> masks, std::vector<cv::Rect> boxes, int gap)
    : masks_(std::move(masks)), boxes_(std::move(boxes)) {
  MACSI_CHECK(masks_.size() == boxes_.size() && gap >= 0);
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * gap + 1, 2 * gap + 1));
  for (size_t i = 0; i < masks_.size(); ++i) {
    const cv::Rect image(0, 0, masks_[i].cols, masks_[i].rows);
    grown_box_.push_back(((boxes_[i] + cv::Size(2 * gap, 2 * gap)) - cv::Point(gap, gap)) & image);
    grown_.emplace_back();
    cv::dilate(masks_[i](grown_box_.back()), grown_.back(), kernel);
  }
}

bool MaskProximity::Touch(int i, int j) const {
  const cv::Rect both = grown_box_[i] & boxes_[j];
  if (both.area() == 0) return false;
  return cv::countNonZero(grown_[i](both - grown_box_[i].tl()) & masks_[j](both)) > 0;
}

perception::StaticSegmenterConfig StillSceneSegments() {
  perception::StaticSegmenterConfig c;
  c.grow_iterations = 20;
  c.min_area_px = 10;
  return c;
}

StillScene ObserveStillScene(const RgbdFrame& frame, const Proprioception* proprioception,
                             const std::vector<Vec3>& home_hands, const StillSceneConfig& config) {
  StillScene out;
  perception::Workspace workspace(config.workspace);
  workspace.Update(frame);
  if (!workspace.table()) return out;
  out.table_found = true;
  const std::vector<perception::StaticSegment> segments = perception::SegmentStaticScene(
      frame.bgr, workspace.depth().empty() ? frame.depth : workspace.depth(), frame.camera.intrinsics,
      workspace.table()->plane, config.segments, workspace.mask());
  std::vector<Vec3> hands = home_hands;
  if (proprioception) hands = {proprioception->hand(Arm::kLeft).pose.translation(),
                               proprioception->hand(Arm::kRight).pose.translation()};
  for (const perception::StaticSegment& s : MergeTouching(segments, frame, config.merge_gap_px)) {
    if (s.area_px < config.min_area_px || !s.centroid_camera) continue;
    const Vec3 c = frame.camera.T_robot_camera * *s.centroid_camera;
    if (c.x() < config.x_min || c.x() > config.x_max || c.y() < config.y_min || c.y() > config.y_max) continue;
    bool robot = false;
    for (const Vec3& h : hands) robot = robot || (c - h).norm() < config.hand_exclusion_m;
    if (robot) continue;
    ObjectCandidate o;
    o.mask = s.mask;
    o.box = s.box;
    o.area_px = s.area_px;
    o.centroid_robot = c;
    o.height_m = s.max_height_m;
    o.touches_border = s.touches_border;
    out.objects.push_back(std::move(o));
  }
  return out;
}

cv::Mat DrawStillScene(const RgbdFrame& frame, const StillScene& scene) {
  cv::Mat vis = frame.bgr.clone();
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectCandidate& o = scene.objects[i];
    const cv::Scalar colour = i == 0 ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 128, 255);
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(o.mask.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(vis, contours, -1, colour, 1);
    cv::rectangle(vis, o.box, colour, 1);
    char text[96];
    std::snprintf(text, sizeof(text), "%zu: %d px (%.2f, %.2f, %.2f)", i, o.area_px, o.centroid_robot.x(),
                  o.centroid_robot.y(), o.centroid_robot.z());
    cv::putText(vis, text, o.box.tl() + cv::Point(0, -3), cv::FONT_HERSHEY_SIMPLEX, 0.35, colour, 1);
  }
  return vis;
}

std::vector<Vec3> SurfacePoints(const RgbdFrame& frame, const ObjectCandidate& o) {
  std::vector<Vec3> points;
  const CameraIntrinsics& k = frame.camera.intrinsics;
  for (int r = o.box.y; r < o.box.y + o.box.height; ++r) {
    const uint8_t* m = o.mask.ptr<uint8_t>(r);
    const float* z = frame.depth.ptr<float>(r);
    for (int c = o.box.x; c < o.box.x + o.box.width; ++c)
      if (m[c] && z[c] > 0) points.push_back(frame.camera.T_robot_camera * k.BackProject(c, r, z[c]));
  }
  return points;
}

appearance::AppearanceInput AppearanceInputOf(const RgbdFrame& frame, const ObjectCandidate& object) {
  appearance::AppearanceInput in;
  in.bgr = frame.bgr;
  in.mask = object.mask;
  in.depth = frame.depth;
  return in;
}

}  // namespace macsi::experiments
