#include "macsi/perception/categories/scene_perception.h"

namespace macsi::perception {

ScenePerception::ScenePerception(const ScenePerceptionConfig& config, const AppearanceReidentifier* appearance)
    : motion_(config.motion, appearance), categorizer_(config.categories), held_(config.held) {}

SceneEntities ScenePerception::Process(const RgbdFrame& frame, const Proprioception* proprioception) {
  SceneEntities scene = motion_.Process(frame);
  categorizer_.Update(&scene, proprioception, frame.camera);
  held_.Update(&scene, proprioception, frame.camera, frame.depth);
  return scene;
}

}  // namespace macsi::perception
