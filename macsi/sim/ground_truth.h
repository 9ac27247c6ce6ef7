#pragma once
/// Simulator ground truth: true object poses and per-pixel object (and robot, caregiver)
/// segmentation.
///
/// The only door to them. Evaluation code (macsi/experiments/evaluation) and tests may open it;
/// perception, curiosity, action and the experiment loop may not (a configure-time check in the
/// top-level CMakeLists.txt and test/boundary_test.cc enforce it).

#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/sim/world.h"

namespace macsi::sim::ground_truth {

struct ObjectState {
  std::string id;
  Pose pose = Pose::Identity();          ///< root body frame in the robot frame
  Vec3 linear_velocity = Vec3::Zero();   ///< m/s, robot frame
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s, robot frame
  double max_body_speed = 0;             ///< fastest point speed over the object's bodies, m/s
};

/// The true state of every scene object, in scene order.
std::vector<ObjectState> ObjectStates(const World& world);
ObjectState ObjectStateOf(const World& world, const std::string& id);

/// Per-pixel object index (scene order; -1 for anything else) as the camera sees the scene now.
cv::Mat Segmentation(const World& world, const std::string& camera);
/// Who owns each pixel, for scoring perception on people and the robot as well as objects:
/// Segmentation's object index (>= 0), or one of these codes.
inline constexpr int kPixelOther = -1;          ///< table, shelf, walls, background
inline constexpr int kPixelRobotLeftArm = -2;   ///< the robot's left arm: upper arm, forearm, hand, fingers
inline constexpr int kPixelRobotRightArm = -3;  ///< the same on the right
inline constexpr int kPixelRobotBody = -4;      ///< the rest of the robot (torso, head)
inline constexpr int kPixelCaregiver = -5;      ///< the caregiver's hand and forearm
/// Per-pixel owner (CV_32S, codes above) as the camera sees the scene now.
cv::Mat OwnerSegmentation(const World& world, const std::string& camera);

/// Index of an object id in scene order; throws if absent.
int ObjectIndex(const World& world, const std::string& id);

/// Centroid, in the robot frame, of the visible surface of object index in a frame (depth from
/// the frame, pixels from the segmentation), or nullopt if no pixel with depth is visible.
std::optional<Vec3> VisibleSurfaceCentroid(const RgbdFrame& frame, const cv::Mat& segmentation, int index);

/// The points, in the robot frame, of the visible surface of object index in a frame (its pixels
/// in the segmentation that have depth in the frame), in pixel order.
std::vector<Vec3> VisibleSurfacePoints(const RgbdFrame& frame, const cv::Mat& segmentation, int index);

/// The lowest point of each geom of an object above the table, metres (to detect lifting).
double LowestPointAboveTable(const World& world, const std::string& id);

}  // namespace macsi::sim::ground_truth
