#pragma once
/// What perception says about the scene at one frame: the entities it tracks, where they are,
/// what they are (robot part, human part, manipulable object) and what moves with what. This is
/// the structure the appearance module (views at the immobile moments), the action layer (3-D
/// targets) and the experiments (push displacements, categorisation scores) consume.
///
/// Conventions:
/// - Entity ids are positive, stable while an entity is tracked (through short occlusions and
///   re-identifications), never reused within a run. 0 means "none".
/// - Pixels are those of the frame's colour image; masks are cropped to the entity's box.
/// - 3-D positions are metres in the robot frame (x forward, y left, z up), from the depth of the
///   entity's visible surface; absent without depth.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"
#include "macsi/perception/motion/plane_fit.h"

namespace macsi::perception {

/// Paper Fig. 4: robot parts (r), human parts (h), manipulable objects (o).
enum class EntityCategory {
  kUnknown = 0,   ///< not enough evidence yet (just appeared, never seen moving or still long)
  kObject = 1,    ///< still when alone, moves only when connected to a robot or human part
  kRobotPart = 2, ///< its motion follows the robot's proprioception (the robot's hand)
  kHumanPart = 3, ///< moves on its own, unrelated to the robot's motion (the caregiver's hand)
};

/// "unknown", "object", "robot", "human".
const char* CategoryName(EntityCategory c);
/// Fig. 4 labels: "?", "o", "r", "h".
const char* CategoryLetter(EntityCategory c);
/// Inverse of CategoryName; throws macsi::Error on an unknown name.
EntityCategory CategoryFromName(std::string_view name);

/// One physical entity seen in the frame.
struct SceneEntity {
  int id = 0;                          ///< stable entity id (> 0)
  cv::Rect box;                        ///< bounding box of the visible pixels, colour-image px
  cv::Mat mask;                        ///< CV_8U of box.size(), 255 = entity pixel; pixels of
                                       ///< different entities never overlap
  int area_px = 0;                     ///< number of mask pixels
  Vec2 image_centroid_px = Vec2::Zero();     ///< mean pixel of the mask (u, v)
  Vec2 image_velocity_px_s = Vec2::Zero();   ///< motion of its features, pixels per second
  std::optional<Vec3> centroid_robot;  ///< mean 3-D point of the visible surface, robot frame, m
  std::optional<Vec3> centroid_camera; ///< the same in the camera optical frame, m
  EntityCategory category = EntityCategory::kUnknown;
  double category_confidence = 0;      ///< in [0, 1]
  std::vector<int> connected_to;       ///< ids of entities moving with this one and touching it
                                       ///< (a hand holding or pushing an object), ascending
  bool moving = false;                 ///< its features move coherently in this frame
  bool visible = true;                 ///< false: kept from memory (occluded or out of sight);
                                       ///< box/mask/centroid are then the last ones seen
  int age_frames = 0;                  ///< frames since the entity was first seen
  int unseen_frames = 0;               ///< consecutive frames it has not been observed
  int num_features = 0;                ///< tracked features it owns in this frame
  int frames_still = 0;                ///< consecutive frames it has not moved

  /// Fig. 4 label including connections, e.g. "o", "r", "r+o", "h+o".
  std::string Label(const std::vector<SceneEntity>& all) const;
};

/// Everything perception outputs for one frame.
struct SceneEntities {
  int64_t frame_index = 0;             ///< RgbdFrame::index
  double time_s = 0;                   ///< RgbdFrame::time_s
  cv::Size image_size;
  std::vector<SceneEntity> entities;   ///< ascending id; includes invisible remembered ones
  cv::Mat labels;                      ///< CV_16U image: entity id per pixel, 0 = none
  std::optional<PlaneFit> table;       ///< the table plane (camera optical frame), if known
  std::optional<Plane> table_robot;    ///< the same plane in the robot frame
  bool scene_still = false;            ///< nothing has moved for the configured still time: a
                                       ///< pre/post moment where views may be collected
  bool camera_moving = false;          ///< the whole view moved (the head), no motion grouping
  bool static_segmentation = false;    ///< this frame ran the static (depth+colour) segmenter

  const SceneEntity* Find(int id) const;
  SceneEntity* Find(int id);
};

/// The entity's mask in a full image of `size` (CV_8U, 255 inside).
cv::Mat FullMask(const SceneEntity& e, cv::Size size);

/// One JSON line of entities.jsonl: {"frame": name, "index", "time_s", "scene_still",
/// "entities": [{"id", "category", "label", "box": [x, y, w, h], "centroid": [x, y, z] | null,
/// "moving", "visible", "connected_to": [...]}]} (centroid in the robot frame, metres).
nlohmann::json ToJson(const SceneEntities& scene, std::string_view frame_name);

/// Draws the entities as in the paper's Fig. 4: mask tint, box, "id:label" (h, o, r, r+o).
cv::Mat DrawSceneEntities(const cv::Mat& bgr, const SceneEntities& scene);

}  // namespace macsi::perception
