#pragma once
/// Shi–Tomasi corners tracked frame to frame by pyramidal Lucas–Kanade with a forward-backward
/// check. Each track remembers its recent positions and the entity that owns it, so that entities
/// are followed through their features (paper §II-D: Shi and Tomasi tracker on moving regions).

#include <deque>
#include <vector>

#include <opencv2/core.hpp>

namespace macsi::perception {

struct FeatureTrackerConfig {
  int max_tracks = 1000;          ///< tracks beyond this are not seeded
  double quality_level = 0.01;    ///< Shi–Tomasi quality, relative to the best corner of the region
  double min_distance_px = 6;     ///< between a new corner and any track
  int block_size = 5;             ///< corner detector window, pixels
  int lk_window_px = 15;          ///< Lucas–Kanade window side, pixels (odd)
  int lk_levels = 3;              ///< pyramid levels above the full image
  int lk_iterations = 20;
  double lk_epsilon = 0.01;       ///< pixels
  double max_fb_error_px = 0.8;   ///< forward-backward round trip error above which a track dies
  int history_frames = 8;         ///< positions kept per track
  int border_px = 3;              ///< tracks closer to the image border die

  template <typename A>
  void Serialize(A* a) {
    a->Visit("max_tracks", &max_tracks);
    a->Visit("quality_level", &quality_level);
    a->Visit("min_distance_px", &min_distance_px);
    a->Visit("block_size", &block_size);
    a->Visit("lk_window_px", &lk_window_px);
    a->Visit("lk_levels", &lk_levels);
    a->Visit("lk_iterations", &lk_iterations);
    a->Visit("lk_epsilon", &lk_epsilon);
    a->Visit("max_fb_error_px", &max_fb_error_px);
    a->Visit("history_frames", &history_frames);
    a->Visit("border_px", &border_px);
  }
};

/// One feature followed across frames.
struct FeatureTrack {
  int id = 0;                     ///< unique within its tracker, never reused
  int owner = 0;                  ///< id of the entity the feature belongs to, 0 = none
  cv::Point2f position;           ///< pixel position in the current frame
  std::deque<cv::Point2f> history;  ///< recent positions, oldest first, current last
  int age = 0;                    ///< frames since the feature was detected
  /// Filled by the motion grouping each frame:
  cv::Point2f velocity{0, 0};     ///< pixels per frame, over the grouping's velocity window
  bool moving = false;
  float depth_m = 0;              ///< depth under the feature, 0 = unknown
  int cluster = -1;               ///< index of this frame's motion cluster, -1 = none
  int disagree_frames = 0;        ///< consecutive frames its motion disagreed with its owner's

  /// Displacement over the last `frames` frames (fewer when the track is younger), per frame.
  cv::Point2f VelocityOver(int frames) const;
};

class FeatureTracker {
 public:
  explicit FeatureTracker(const FeatureTrackerConfig& config);

  /// Tracks every feature from the previous image into `gray` (CV_8U); failed tracks are
  /// removed. The first call only stores the image.
  void Track(const cv::Mat& gray);

  /// Detects up to max_new corners in the current image where `mask` (CV_8U) is set and no
  /// track lies within min_distance_px. New tracks get the owner found in `owners` (CV_32S entity
  /// id per pixel, optional; 0 = none). Returns the number of tracks added.
  int Seed(const cv::Mat& mask, const cv::Mat& owners, int max_new);

  std::vector<FeatureTrack>& tracks() { return tracks_; }
  const std::vector<FeatureTrack>& tracks() const { return tracks_; }
  /// Removes the tracks for which pred is true.
  template <typename Pred>
  void RemoveIf(Pred pred) {
    std::erase_if(tracks_, pred);
  }
  int frames() const { return frames_; }
  const cv::Mat& gray() const { return gray_; }

 private:
  FeatureTrackerConfig config_;
  std::vector<cv::Mat> prev_pyramid_;
  cv::Mat gray_;
  std::vector<FeatureTrack> tracks_;
  int next_id_ = 1;
  int frames_ = 0;
};

}  // namespace macsi::perception
