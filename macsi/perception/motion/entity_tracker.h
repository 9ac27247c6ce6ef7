#pragma once
/// Entities with stable ids, followed through the features they own.
///
/// Each tracked feature carries the id of the entity it belongs to. A coherently moving cluster
/// of features is attributed to the entities whose features it contains; a cluster made of
/// several entities' features is a connected pair (a hand holding or pushing an object); a
/// cluster with no owner is re-identified by position (and appearance, through the hook) with a
/// recently lost entity, or becomes a new entity. Features whose motion disagrees with their
/// owner's are released. Static segments, found at the immobile moments, refresh the masks of
/// still entities, re-identify those that were occluded, and create the new ones. An entity
/// survives short occlusions (a hand passing over it) in memory.

#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/motion/appearance_reidentifier.h"
#include "macsi/perception/motion/feature_tracker.h"
#include "macsi/perception/motion/motion_grouping.h"
#include "macsi/perception/motion/scene_entities.h"
#include "macsi/perception/motion/static_segmenter.h"

namespace macsi::perception {

struct EntityTrackerConfig {
  int min_participant_tracks = 3;   ///< an entity takes part in a cluster with >= this many features
  double min_owner_share = 0.2;     ///< ... making >= this share of the cluster, and
  double min_entity_share = 0.5;    ///< ... >= this share of its own live features (unless it makes
                                    ///<     most of the cluster): a few dragged features don't count
  /// An ownerless cluster next to a cluster of an entity, moving alike (within this velocity
  /// difference, px/frame, plus the relative share of its speed), is more of that entity.
  double join_velocity_tolerance_px = 1.5;
  double join_velocity_tolerance_rel = 0.3;
  int disown_frames = 3;
  /// An entity younger than this, never seen standing still, that moves in one group with an
  /// older entity is a fragment of it and is merged into it.
  int fragment_merge_frames = 15;            ///< features disagreeing this long with their owner are released
  int max_unseen_frames = 20;       ///< an entity only ever seen moving is forgotten after this
  int max_unseen_static_frames = 300;  ///< an entity seen standing still is remembered this long
  double reid_distance_px = 45;     ///< re-identification radius around the predicted position
  double reid_distance_m = 0.06;    ///< ... in 3-D when depth is known
  double static_match_iou = 0.3;    ///< a static segment overlapping an entity this much is it
  double min_appearance_similarity = 0.6;  ///< appearance hook threshold
  int connected_hold_frames = 8;    ///< a connection persists this long while the two still touch
  int mask_dilate_px = 9;           ///< moving masks: the flow mask grown by this much, then cut
  double mask_max_distance_px = 25; ///< pixels farther from any feature of the entity are not it
  double occluded_visible_share = 0.25;  ///< below this visible share a still entity is occluded
  double min_moving_height_m = 0.01;     ///< with depth, moving pixels lower than this above the
                                         ///< table are the table (flow bleeding), not the mover
  /// A pixel of a still entity whose depth has changed less than this since the entity was seen
  /// there is still that entity: a mover next to it does not claim it (flow and frame difference
  /// bleed over the edge of a hand reaching for an object), metres.
  double still_depth_tolerance_m = 0.015;
  /// An entity only ever seen moving that travelled less than this (pixels, summed over its
  /// moving frames) and then stays still this long is motion noise (fluttering, flicker): dropped.
  double min_travel_px = 15;
  int noise_still_frames = 30;

  template <typename A>
  void Serialize(A* a) {
    a->Visit("min_participant_tracks", &min_participant_tracks);
    a->Visit("min_owner_share", &min_owner_share);
    a->Visit("min_entity_share", &min_entity_share);
    a->Visit("join_velocity_tolerance_px", &join_velocity_tolerance_px);
    a->Visit("join_velocity_tolerance_rel", &join_velocity_tolerance_rel);
    a->Visit("disown_frames", &disown_frames);
    a->Visit("fragment_merge_frames", &fragment_merge_frames);
    a->Visit("max_unseen_frames", &max_unseen_frames);
    a->Visit("max_unseen_static_frames", &max_unseen_static_frames);
    a->Visit("reid_distance_px", &reid_distance_px);
    a->Visit("reid_distance_m", &reid_distance_m);
    a->Visit("static_match_iou", &static_match_iou);
    a->Visit("min_appearance_similarity", &min_appearance_similarity);
    a->Visit("connected_hold_frames", &connected_hold_frames);
    a->Visit("mask_dilate_px", &mask_dilate_px);
    a->Visit("mask_max_distance_px", &mask_max_distance_px);
    a->Visit("occluded_visible_share", &occluded_visible_share);
    a->Visit("min_moving_height_m", &min_moving_height_m);
    a->Visit("still_depth_tolerance_m", &still_depth_tolerance_m);
    a->Visit("min_travel_px", &min_travel_px);
    a->Visit("noise_still_frames", &noise_still_frames);
  }
};

/// What the tracker needs to know about the current frame.
struct TrackingContext {
  const RgbdFrame* frame = nullptr;
  cv::Mat depth;        ///< CV_32F metres (small holes filled), empty without depth
  cv::Mat height;       ///< CV_32F height above the table, NaN unknown; empty without a table
  cv::Mat workspace;    ///< CV_8U workspace mask
  cv::Mat moving;       ///< CV_8U moving mask (dense flow)
  cv::Mat depth_edges;  ///< CV_8U depth discontinuities, empty without depth
  double dt_s = 1.0 / 30;
};

class EntityTracker {
 public:
  explicit EntityTracker(const EntityTrackerConfig& config,
                         const AppearanceReidentifier* appearance = nullptr);

  /// Attributes this frame's motion clusters to entities (creating, re-identifying, connecting
  /// them), updates the owners of the features and the masks of the moving entities.
  void UpdateFromMotion(const TrackingContext& ctx, std::vector<FeatureTrack>* tracks,
                        const std::vector<MotionCluster>& clusters);

  /// Matches static segments to the still entities (refreshing their masks), re-identifies
  /// remembered ones, creates new ones and gives them the features inside them. `covered` (CV_8U)
  /// is where the segmenter looked: remembered entities there that no segment explains and that
  /// nothing occludes are fading out.
  void UpdateFromStatic(const TrackingContext& ctx, std::vector<FeatureTrack>* tracks,
                        const std::vector<StaticSegment>& segments, const cv::Mat& covered);

  /// Ends the frame: ages entities, forgets the lost ones, composes the visible masks (moving
  /// entities in front), 3-D centroids in the robot frame, connections, and returns the scene.
  SceneEntities Finish(const TrackingContext& ctx, const std::vector<FeatureTrack>& tracks);

  /// CV_32S image of entity ids (0 = none) of the last Finish(), for seeding features.
  const cv::Mat& owner_map() const { return owner_map_; }
  /// The owner of a feature seeded now at each pixel (CV_32S): owner_map() without the pixels of
  /// still entities that something nearer now covers.
  const cv::Mat& seed_owner_map() const { return seed_owner_map_; }
  /// Entities that would like more features (few alive), by id.
  std::vector<int> EntitiesNeedingFeatures(int min_features) const;
  int num_entities() const { return static_cast<int>(entities_.size()); }

 private:
  struct Entity {
    int id = 0;
    cv::Rect box;
    cv::Mat mask;                  // CV_8U of box.size(): last observed pixels
    int area_px = 0;
    Vec2 centroid_px = Vec2::Zero();
    Vec2 velocity_px = Vec2::Zero();   // pixels per frame
    std::optional<Vec3> centroid_camera;
    float surface_depth_m = 0;     // median depth of the last observed mask, 0 unknown
    cv::Mat depth;                 // CV_32F of box.size(): the depth when the mask was observed
    int64_t first_frame = 0;
    int unseen = 0;
    int frames_still = 0;
    bool moving = false;
    bool visible = true;
    bool observed_this_frame = false;
    bool seen_static = false;      // ever matched to a static segment
    int num_tracks = 0;
    double travel_px = 0;          // summed image motion while moving
    std::map<int, int> connected;  // other id -> frames the connection still holds
  };

  Entity& NewEntity();
  int FindByPosition(const TrackingContext& ctx, const Vec2& centroid_px,
                     const std::optional<Vec3>& centroid_camera, const cv::Mat& full_mask,
                     bool moving_only) const;
  void SetMask(Entity* e, const cv::Mat& full_mask, const TrackingContext& ctx);

  EntityTrackerConfig config_;
  const AppearanceReidentifier* appearance_;
  std::map<int, Entity> entities_;
  std::set<std::pair<int, int>> co_moving_;  // (a, b), a < b: moved in one cluster this frame
  int next_id_ = 1;
  int64_t frame_ = 0;
  cv::Mat owner_map_;
  cv::Mat seed_owner_map_;
};

}  // namespace macsi::perception
