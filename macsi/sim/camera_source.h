#pragma once
/// The simulated camera as an RgbdSource: each Next() lets 1/fps of simulated time pass (physics
/// steps, with whatever controllers are attached) and renders a frame.

#include <memory>
#include <string>

#include "macsi/common/rgbd_source.h"
#include "macsi/sim/world.h"

namespace macsi::sim {

class CameraSource : public RgbdSource {
 public:
  /// Frames from camera of world (not owned), for at most max_frames frames (0: unlimited).
  CameraSource(World& world, std::string camera = kOverheadCamera, int64_t max_frames = 0);
  /// Owns a world built from a scene file (`macsi perceive --source sim:SCENE`).
  static std::unique_ptr<CameraSource> FromSceneFile(const std::string& scene_path, int64_t max_frames);

  std::optional<RgbdFrame> Next() override;
  std::string Describe() const override;

 private:
  std::unique_ptr<World> owned_;
  World& world_;
  std::string camera_;
  int64_t max_frames_;
  int64_t produced_ = 0;
  std::string description_;
};

}  // namespace macsi::sim
