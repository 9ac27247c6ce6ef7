#pragma once
/// Perception I as one step: RGB-D frame + proprioception in, SceneEntities out (ids, masks,
/// boxes, 3-D centroids in the robot frame, categories, connections, motion state). This is the
/// `Process(frame, proprioception) -> SceneEntities` of the architecture; the appearance module
/// adds Learn/Recognize on top of it.

#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/categories/categorizer.h"
#include "macsi/perception/categories/held_object.h"
#include "macsi/perception/motion/motion_pipeline.h"

namespace macsi::perception {

struct ScenePerceptionConfig {
  MotionPipelineConfig motion;
  CategorizerConfig categories;
  HeldObjectConfig held;

  template <typename A>
  void Serialize(A* a) {
    a->Visit("motion", &motion);
    a->Visit("categories", &categories);
    a->Visit("held", &held);
  }
};

class ScenePerception {
 public:
  /// `appearance` (optional, not owned, outlives this object) helps re-identification.
  explicit ScenePerception(const ScenePerceptionConfig& config,
                           const AppearanceReidentifier* appearance = nullptr);

  /// One frame. `proprioception` is the robot's reading closest in time to the frame, or null
  /// without a robot (every moving entity is then a human part or an object).
  SceneEntities Process(const RgbdFrame& frame, const Proprioception* proprioception = nullptr);

  const MotionPipeline& motion() const { return motion_; }
  const Categorizer& categorizer() const { return categorizer_; }
  const HeldObjects& held() const { return held_; }

 private:
  MotionPipeline motion_;
  Categorizer categorizer_;
  HeldObjects held_;
};

}  // namespace macsi::perception
