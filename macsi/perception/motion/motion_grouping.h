#pragma once
/// Where things move, and which features move together: dense optical flow gives the moving
/// regions; features are grouped by relative motion and distance into proto-object clusters
/// (paper §II-D).

#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/video/tracking.hpp>

#include "macsi/perception/motion/feature_tracker.h"

namespace macsi::perception {

struct MotionConfig {
  int flow_downscale = 2;         ///< dense flow runs on an image this many times smaller
  int dis_preset = 0;             ///< DIS optical flow preset: 0 ultrafast, 1 fast, 2 medium
  double moving_flow_px = 0.8;    ///< flow magnitude above which a pixel moves, full-res px/frame
  /// The flow mask is trimmed to where the image changed by more than this between the two
  /// frames (grey levels, grown by diff_grow_px): the flow of fast movers spreads over still
  /// surroundings. 0 disables the trim.
  int diff_threshold = 10;
  int diff_grow_px = 6;
  int mask_close_px = 7;          ///< closing of the moving mask (fills gaps inside movers)
  int min_region_px = 60;         ///< moving regions smaller than this are ignored
  int velocity_window_frames = 3; ///< a track's velocity is its displacement over this many frames
  double moving_track_px = 0.5;   ///< per-frame speed above which a track moves
  double group_distance_px = 30;  ///< max distance between neighbouring features of a cluster
  double group_depth_jump_m = 0.06;   ///< max depth difference between neighbours (with depth)
  double velocity_tolerance_px = 1.0; ///< max velocity difference between neighbours, px/frame,
  double velocity_tolerance_rel = 0.4; ///< ... plus this share of the faster one's speed
  int min_cluster_tracks = 4;     ///< smaller clusters are not proto-objects
  /// When more than this share of the workspace moves, the camera is taken to be moving and no
  /// proto-object is formed from motion.
  double camera_motion_share = 0.5;

  template <typename A>
  void Serialize(A* a) {
    a->Visit("flow_downscale", &flow_downscale);
    a->Visit("dis_preset", &dis_preset);
    a->Visit("moving_flow_px", &moving_flow_px);
    a->Visit("diff_threshold", &diff_threshold);
    a->Visit("diff_grow_px", &diff_grow_px);
    a->Visit("mask_close_px", &mask_close_px);
    a->Visit("min_region_px", &min_region_px);
    a->Visit("velocity_window_frames", &velocity_window_frames);
    a->Visit("moving_track_px", &moving_track_px);
    a->Visit("group_distance_px", &group_distance_px);
    a->Visit("group_depth_jump_m", &group_depth_jump_m);
    a->Visit("velocity_tolerance_px", &velocity_tolerance_px);
    a->Visit("velocity_tolerance_rel", &velocity_tolerance_rel);
    a->Visit("min_cluster_tracks", &min_cluster_tracks);
    a->Visit("camera_motion_share", &camera_motion_share);
  }
};

/// Dense optical flow (DIS) between consecutive images and the mask of moving pixels.
class DenseMotion {
 public:
  explicit DenseMotion(const MotionConfig& config);

  /// Computes the flow from the previous image to `gray` and the moving mask, restricted to
  /// `workspace` (CV_8U, optional). The first call yields an empty (all-still) mask.
  void Update(const cv::Mat& gray, const cv::Mat& workspace);

  /// CV_8U full-resolution mask, 255 = moving.
  const cv::Mat& moving_mask() const { return moving_; }
  /// Share of the workspace that moves, in [0, 1].
  double moving_share() const { return moving_share_; }
  /// Flow at reduced resolution (CV_32FC2, pixels of the reduced image per frame).
  const cv::Mat& flow() const { return flow_; }

 private:
  MotionConfig config_;
  cv::Ptr<cv::DISOpticalFlow> dis_;
  cv::Mat prev_small_, flow_, moving_;
  double moving_share_ = 0;
};

/// A group of features moving coherently: one proto-object candidate.
struct MotionCluster {
  std::vector<int> tracks;     ///< indices into the tracker's track vector
  cv::Point2f velocity{0, 0};  ///< mean velocity, pixels per frame
  cv::Rect box;                ///< bounding box of the features
};

/// Updates every track's velocity/moving flag/depth and groups the moving ones: two features are
/// neighbours when closer than group_distance_px, at similar depth (when known) and with similar
/// velocities; clusters are the connected components of that graph with at least
/// min_cluster_tracks features. `moving_mask` (optional) vetoes features outside moving regions,
/// `depth` (CV_32F, optional) gives depth_m. Sets each track's `cluster`.
std::vector<MotionCluster> GroupMovingTracks(std::vector<FeatureTrack>* tracks,
                                             const cv::Mat& moving_mask, const cv::Mat& depth,
                                             const MotionConfig& config);

}  // namespace macsi::perception
