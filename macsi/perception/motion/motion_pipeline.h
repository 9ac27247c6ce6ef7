#pragma once
/// The per-frame motion perception of the paper's Fig. 3, from RGB-D frames to entities: the
/// workspace (table plane), dense flow and moving regions, Shi–Tomasi features tracked by
/// pyramidal Lucas–Kanade, grouping into proto-objects, static segmentation at the immobile
/// moments, and entity tracking with stable ids. Categories are left unknown here; the
/// categories module fills them from proprioception (see categories/scene_perception.h).

#include <optional>

#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/motion/appearance_reidentifier.h"
#include "macsi/perception/motion/entity_tracker.h"
#include "macsi/perception/motion/feature_tracker.h"
#include "macsi/perception/motion/motion_grouping.h"
#include "macsi/perception/motion/scene_entities.h"
#include "macsi/perception/motion/static_segmenter.h"
#include "macsi/perception/motion/workspace.h"

namespace macsi::perception {

struct MotionPipelineConfig {
  WorkspaceConfig workspace;
  FeatureTrackerConfig features;
  MotionConfig motion;
  StaticSegmenterConfig static_segments;
  EntityTrackerConfig entities;
  int still_frames = 10;          ///< nothing moved for this many frames: the scene is still
  /// Static segments are only sought where nothing moved for this many frames (a hand pausing
  /// is not an object).
  int static_min_still_frames = 15;
  int static_period_frames = 15;  ///< static segmentation of the non-moving regions this often
                                  ///< (0: only when the scene becomes still)
  int max_new_features = 150;     ///< features seeded per frame at most
  int entity_min_features = 25;   ///< visible entities with fewer features get new ones
  double moving_depth_edge_m = 0.02;    ///< depth discontinuities that cut moving masks: a jump
  double moving_depth_edge_rel = 0.03;  ///< above this + this * depth

  template <typename A>
  void Serialize(A* a) {
    a->Visit("workspace", &workspace);
    a->Visit("features", &features);
    a->Visit("motion", &motion);
    a->Visit("static_segments", &static_segments);
    a->Visit("entities", &entities);
    a->Visit("still_frames", &still_frames);
    a->Visit("static_min_still_frames", &static_min_still_frames);
    a->Visit("static_period_frames", &static_period_frames);
    a->Visit("max_new_features", &max_new_features);
    a->Visit("entity_min_features", &entity_min_features);
    a->Visit("moving_depth_edge_m", &moving_depth_edge_m);
    a->Visit("moving_depth_edge_rel", &moving_depth_edge_rel);
  }
};

/// Milliseconds spent in each stage of the last Process() call.
struct MotionStageTimes {
  double workspace = 0, features = 0, flow = 0, grouping = 0, entities = 0, static_segmentation = 0,
         seeding = 0, total = 0;
};

class MotionPipeline {
 public:
  /// `appearance` (optional, not owned, must outlive the pipeline) helps re-identification.
  explicit MotionPipeline(const MotionPipelineConfig& config,
                          const AppearanceReidentifier* appearance = nullptr);

  /// Processes the next frame of a sequence (frames must come in order, from one camera).
  SceneEntities Process(const RgbdFrame& frame);

  const MotionPipelineConfig& config() const { return config_; }
  const Workspace& workspace() const { return workspace_; }
  const FeatureTracker& features() const { return features_; }
  const DenseMotion& dense_motion() const { return dense_; }
  const MotionStageTimes& last_times() const { return times_; }

 private:
  MotionPipelineConfig config_;
  Workspace workspace_;
  FeatureTracker features_;
  DenseMotion dense_;
  EntityTracker entities_;
  int64_t frames_ = 0;
  int still_count_ = 0;
  cv::Mat still_age_;  // CV_8U per pixel: frames since it last moved (saturates at 255)
  double last_time_s_ = 0;
  MotionStageTimes times_;
};

}  // namespace macsi::perception
