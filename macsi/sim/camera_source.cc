#include "macsi/sim/camera_source.h"

namespace macsi::sim {

CameraSource::CameraSource(World& world, std::string camera, int64_t max_frames)
    : world_(world), camera_(std::move(camera)), max_frames_(max_frames), description_("sim:" + camera_) {
  world_.camera_settings(camera_);  // validates the camera name
}

std::unique_ptr<CameraSource> CameraSource::FromSceneFile(const std::string& scene_path, int64_t max_frames) {
  const ObjectCatalogue cat = LoadDefaultCatalogue();
  auto world = World::Create(ReadSceneYaml(scene_path), cat);
  auto src = std::make_unique<CameraSource>(*world, kOverheadCamera, max_frames);
  src->owned_ = std::move(world);
  src->description_ = "sim:" + scene_path;
  return src;
}

std::optional<RgbdFrame> CameraSource::Next() {
  if (max_frames_ > 0 && produced_ >= max_frames_) return std::nullopt;
  if (produced_ > 0) world_.StepFor(1.0 / world_.camera_settings(camera_).fps);
  ++produced_;
  return world_.Render(camera_);
}

std::string CameraSource::Describe() const { return description_; }

}  // namespace macsi::sim
