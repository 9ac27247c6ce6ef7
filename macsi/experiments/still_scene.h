#pragma once
/// The robot's look at the table when the scene is immobile (the paper's pre and post moments):
/// the table plane and the static proto-objects standing on it (perception/motion), with the
/// robot's own hands set apart using its proprioception. This is what views are collected from
/// and what the evaluation images go through.

#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/appearance/low_level_features.h"
#include "macsi/perception/motion/static_segmenter.h"
#include "macsi/perception/motion/workspace.h"

namespace macsi::experiments {

/// The static segmenter's defaults but for two figures, as a still look at one object needs them:
/// - grow_iterations 20 instead of 6: the pieces the segmenter cuts off go back to the adjacent
///   part across up to about 20 px. Seen from above, the body of the standing toy chicken between
///   its head (nearer by 5-9 cm: a depth discontinuity) and its tail is 10-15 px wide at 1 m; with
///   6 passes it stayed unlabelled, head and tail were 10-15 px apart, beyond merge_gap_px, and the
///   chicken was two objects (in half of the chicken's steps of experiment III-B with ten objects).
/// - min_area_px 10 instead of 120: a piece beyond a depth discontinuity is not grown into, so a
///   piece under min_area_px was dropped. The sitting bear's arms and feet, lower than its belly,
///   are such pieces; the bear lost up to an eighth of its pixels, differently at pre and post.
///   Kept as segments, they join their object by merge_gap_px; what stays alone is dropped by
///   StillSceneConfig::min_area_px.
/// The tracking pipeline (perception/motion) keeps the defaults, where a hand often rests beside
/// an object.
perception::StaticSegmenterConfig StillSceneSegments();

struct StillSceneConfig {
  perception::WorkspaceConfig workspace;
  perception::StaticSegmenterConfig segments = StillSceneSegments();
  /// Where objects are looked for: segment centroids in this box of the robot frame, metres.
  /// (x_min keeps the robot's forearms, which enter the view from its side, out.)
  double x_min = 0.17, x_max = 0.95, y_min = -0.9, y_max = 0.9;
  /// Segments whose centroid lies this close to one of the robot's hands (proprioception) are
  /// the robot's own body, metres.
  double hand_exclusion_m = 0.11;
  /// The push study's look (ObservePushScene) takes segments whose centroid lies higher than
  /// this (robot frame z, m) for the robot's head, which turns with its gaze, and upper torso:
  /// a toy on the table has its centroid under 0.15 m, the robot's hands at rest are at 0.24 m.
  double body_min_z_m = 0.30;
  /// Segments smaller than this are noise, pixels.
  int min_area_px = 150;
  /// Segments whose masks come this close (pixels) are parts of one object (the segmenter cuts
  /// toys along their concave creases, e.g. a bear's neck); 0 keeps every segment apart. The
  /// experiments put one object on the table at a time, so they merge.
  int merge_gap_px = 4;
};

/// One object candidate.
struct ObjectCandidate {
  cv::Mat mask;            ///< CV_8U, image size, 255 inside
  cv::Rect box;            ///< pixels
  int area_px = 0;
  Vec3 centroid_robot = Vec3::Zero();  ///< centroid of the visible surface, robot frame, m
  double height_m = 0;     ///< highest point above the table, m
  bool touches_border = false;
};

struct StillScene {
  std::vector<ObjectCandidate> objects;  ///< by decreasing area
  bool table_found = false;
  /// The single object when exactly one was found.
  const ObjectCandidate* single() const { return objects.size() == 1 ? &objects[0] : nullptr; }
  /// The largest object, if any.
  const ObjectCandidate* largest() const { return objects.empty() ? nullptr : &objects[0]; }
};

/// Segments a still frame. proprioception (optional) gives the robot's hands; without it the hands
/// are assumed at home_hands (robot frame), e.g. for images recorded with the robot at rest.
StillScene ObserveStillScene(const RgbdFrame& frame, const Proprioception* proprioception,
                             const std::vector<Vec3>& home_hands, const StillSceneConfig& config);

/// Which of a set of masks come within `gap` pixels of one another: each mask is dilated by the
/// gap (an ellipse) within its bounding box grown by the gap, once, and pairs are tested there.
/// The masks are image-sized CV_8U; only the region of each box is read.
class MaskProximity {
 public:
  MaskProximity() = default;  ///< no masks
  MaskProximity(std::vector<cv::Mat> masks, std::vector<cv::Rect> boxes, int gap);
  /// Whether mask j has a pixel within the gap of mask i (symmetric in i and j).
  bool Touch(int i, int j) const;
  int size() const { return static_cast<int>(masks_.size()); }

 private:
  std::vector<cv::Mat> masks_;
  std::vector<cv::Rect> boxes_, grown_box_;
  std::vector<cv::Mat> grown_;  // each mask dilated by the gap, within grown_box_
};

/// The frame with the candidates drawn (boxes, mask outlines, centroids), for humans.
cv::Mat DrawStillScene(const RgbdFrame& frame, const StillScene& scene);

/// The robot-frame points of a candidate's visible surface: its masked pixels with depth, in
/// pixel order.
std::vector<Vec3> SurfacePoints(const RgbdFrame& frame, const ObjectCandidate& object);

/// The appearance module's input for a candidate: the frame's colour and depth with its mask.
appearance::AppearanceInput AppearanceInputOf(const RgbdFrame& frame, const ObjectCandidate& object);

}  // namespace macsi::experiments
