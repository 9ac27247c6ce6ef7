#pragma once
/// The object a robot hand holds, from the robot's own senses: while both finger pads press on
/// something, what the camera sees between them is the held object. Motion alone cannot tell a
/// can closed in the fingers from the fingers (they move as one, and the can has few corners of
/// its own left in view), so once the grip closes, the object entity nearest the grasp point
/// takes the visible pixels around that point from the robot's entities, and lets go of the
/// pixels it remembered elsewhere. Nothing here reads colour.

#include <optional>

#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/motion/scene_entities.h"

namespace macsi::perception {

struct HeldObjectConfig {
  bool enabled = true;
  double min_touch_n = 0.3;      ///< both pads press at least this (N): the hand holds something
  double pick_radius_m = 0.08;   ///< the held entity: the object entity nearest the grasp point
                                 ///< (3-D centroid) within this when the grip closes
  double radius_m = 0.045;       ///< pixels this close to the grasp point (metres at its depth)
  double depth_window_m = 0.08;  ///< ... whose depth is within this of the grasp point's are held

  template <typename A>
  void Serialize(A* a) {
    a->Visit("enabled", &enabled);
    a->Visit("min_touch_n", &min_touch_n);
    a->Visit("pick_radius_m", &pick_radius_m);
    a->Visit("radius_m", &radius_m);
    a->Visit("depth_window_m", &depth_window_m);
  }
};

class HeldObjects {
 public:
  explicit HeldObjects(const HeldObjectConfig& config) : config_(config) {}

  /// Rewrites the masks, boxes, areas, 3-D centroids, connections and the label image of scene
  /// for each hand that holds an object. `depth` is the frame's metric depth (CV_32F, may be
  /// empty: then only the image distance counts).
  void Update(SceneEntities* scene, const Proprioception* proprioception, const CameraModel& camera,
              const cv::Mat& depth);

  /// The entity id each hand (indexed by Arm) holds, 0 = none.
  int held(Arm arm) const { return held_[static_cast<int>(arm)]; }

 private:
  HeldObjectConfig config_;
  int held_[2] = {0, 0};
};

}  // namespace macsi::perception
