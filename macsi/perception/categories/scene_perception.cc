#include "macsi/perception/categories/scene_perception.h"

namespace macsi::perception {

ScenePerception::ScenePerception(const ScenePerceptionConfig& config, const AppearanceReidentifier* appearance)
    : motion_(config.motion, appearance), categorizer_(config.categories) {}

SceneEntities ScenePerception::Process(const RgbdFrame& frame, const Proprioception* proprioception) {
  SceneEntities scene = motion_.Process(frame);
  categorizer_.Update(&scene, proprioception, frame.camera);
  return scene;
}

}  // namespace macsi::perception
