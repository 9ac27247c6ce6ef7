#pragma once
/// The simulated tabletop world: MuJoCo physics of the robot, the caregiver's hand, the table and
/// the objects of a scene, and offscreen RGB-D cameras (the overhead sensor and the robot's head
/// camera) rendered on Mesa.
///
/// This header exposes no simulator state that a robot could not sense: frames from cameras and
/// the passage of time. True object poses and segmentation are behind sim/ground_truth.h (for
/// evaluation and tests only); the caregiver's view of the table is sim/world_query.h; the robot's
/// joints are driven through the body interface (macsi/body/).

#include <memory>
#include <string>
#include <vector>

#include "macsi/common/rgbd_frame.h"
#include "macsi/sim/catalogue.h"
#include "macsi/sim/depth_noise.h"
#include "macsi/sim/scene.h"

namespace macsi::sim {

namespace internal {
struct MujocoAccess;
}

struct WorldConfig {
  double timestep_s = 0.002;  ///< physics step, seconds
  double settle_s = 1.0;      ///< simulated time given to the objects to settle after placement
  TableGeometry table;
  DepthNoiseConfig depth_noise;
  CameraSettings head_camera{320, 240, 30, false};  ///< the robot's eye camera
};

/// Camera names.
inline constexpr const char* kOverheadCamera = "overhead";
inline constexpr const char* kHeadCamera = "head";

class World {
 public:
  /// Builds and settles the world; throws macsi::Error on an invalid scene.
  static std::unique_ptr<World> Create(const SceneSpec& scene, const ObjectCatalogue& catalogue,
                                       const WorldConfig& config = {});
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances physics by n steps.
  void Step(int n = 1);
  /// Advances physics by (at least) the given simulated time.
  void StepFor(double seconds);
  double time() const;      ///< simulated seconds since the world was built (after settling)
  double timestep() const;  ///< seconds

  /// Renders one RGB-D frame from a camera ("overhead" or "head"); depth noise follows that
  /// camera's settings unless overridden. Noise is seeded by (scene seed, frame counter).
  RgbdFrame Render(const std::string& camera);
  RgbdFrame Render(const std::string& camera, bool noise);
  /// Intrinsics and current pose of a camera.
  CameraModel Camera(const std::string& camera) const;
  const CameraSettings& camera_settings(const std::string& camera) const;

  const SceneSpec& scene() const;
  const WorldConfig& config() const;
  /// Ids of the scene's objects, on the table or on the storage shelf.
  std::vector<std::string> object_ids() const;
  /// The name the caregiver uses for an object id.
  const ObjectSpec& object_spec(const std::string& id) const;

  /// The complete mutable state (physics, controls, attachments, counters) as bytes, and back:
  /// a world restored from a snapshot continues exactly as the original would.
  std::string SaveState() const;
  void RestoreState(const std::string& bytes);

  /// The MJCF text the world was compiled from (for debugging and `macsi render --mjcf`).
  const std::string& mjcf() const;

 private:
  friend struct internal::MujocoAccess;
  struct Impl;
  explicit World(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace macsi::sim
