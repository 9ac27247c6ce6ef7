#pragma once
/// A scene: which objects, where, which way up. Read from a small YAML file:
///
///   seed: 7                      # seeds every random choice of the world (noise, random sides)
///   objects:
///     - id: red_bear             # catalogue id
///       position: [0.35, 0.05]   # x, y on the table, robot frame, metres (omit: storage shelf)
///       yaw_deg: 30              # rotation about the vertical (default 0)
///       side: sitting            # a resting side of the object (default: its first side)
///     - id: yellow_car           # no position: kept on the storage shelf, out of view
///   camera:                      # optional, the overhead RGB-D sensor
///     width: 640
///     height: 480
///     fps: 30
///     noise: true
///
/// Unknown keys, unknown objects or sides, positions off the table and overlapping objects are
/// errors with a precise message.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"
#include "macsi/sim/catalogue.h"

namespace macsi::sim {

/// The table top in the robot frame (z = 0 plane): the region objects may be placed in.
struct TableGeometry {
  double x_min = 0.16, x_max = 0.95;  ///< metres
  double y_min = -0.88, y_max = 0.88;
  /// The workspace: where the robot can act and the sensor sees well.
  double work_x_min = 0.22, work_x_max = 0.46;
  double work_y_min = -0.22, work_y_max = 0.22;
};

struct ObjectPlacement {
  std::string id;
  std::optional<Vec2> position;  ///< on the table (robot frame x, y); nullopt: storage shelf
  double yaw_rad = 0;
  std::string side;  ///< empty: the object's first side
};

/// Settings of one simulated camera.
struct CameraSettings {
  int width = 640;
  int height = 480;
  double fps = 30;    ///< frames per second of simulated time
  bool noise = true;  ///< Kinect-like depth noise
};

struct SceneSpec {
  uint64_t seed = 0;
  std::vector<ObjectPlacement> objects;
  CameraSettings camera;

  /// Checks ids, sides, positions and overlaps against the catalogue; throws macsi::Error.
  void Validate(const ObjectCatalogue& catalogue, const TableGeometry& table = {}) const;
};

/// Parses a scene file (see the format above); validation against a catalogue is separate.
SceneSpec ReadSceneYaml(const std::filesystem::path& path);
SceneSpec ParseSceneYaml(const std::string& text, const std::string& context);
std::string SceneToYaml(const SceneSpec& scene);

/// A scene with the given objects placed on the table in the workspace, spread on a grid with
/// seeded yaw and sides (first side unless random_sides).
SceneSpec MakeTableScene(const std::vector<std::string>& ids, const ObjectCatalogue& catalogue,
                         uint64_t seed, bool random_sides = false);

}  // namespace macsi::sim
