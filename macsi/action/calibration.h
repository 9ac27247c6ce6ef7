#pragma once
/// Camera calibration by the robot itself: the hand visits known joint configurations in front
/// of the RGB-D sensor; in each frame a small detector finds the coloured marker on the back of
/// the hand (colour, and difference against a frame taken with the hand away) and measures its
/// 3-D position in the camera frame from the depth; the robot's kinematics says where the marker
/// is in the robot frame; a rigid fit (Umeyama, no scale) of the two point sets gives
/// T_robot_camera and its residual.
///
/// Only the frames' pixels and intrinsics are used (never their stored camera pose).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

#include "macsi/body/robot_body.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/common/time_observer.h"

namespace macsi {
class YamlReader;
}

namespace macsi::action {

/// Finds the hand marker in a frame.
struct MarkerDetectorConfig {
  /// HSV window of the marker's colour (OpenCV ranges: hue 0..180, saturation and value 0..255).
  int hue_min = 140, hue_max = 165;
  int saturation_min = 120;
  int value_min = 60;
  /// A pixel belongs to the marker only if it also differs from the background frame by this
  /// much (sum of absolute BGR differences), when a background is given.
  int background_difference_min = 40;
  /// Fewest marker pixels with depth for a detection.
  int min_pixels = 12;
  /// Radius of the marker sphere, m: the visible surface lies this much before its centre.
  double marker_radius_m = 0.012;
};

/// The marker's centre in the camera's optical frame (m) and the pixels it was measured from,
/// or nullopt when not found.
struct MarkerDetection {
  Vec3 position_camera = Vec3::Zero();
  Vec2 pixel = Vec2::Zero();  ///< centroid, pixels
  int pixels = 0;
};
std::optional<MarkerDetection> DetectMarker(const RgbdFrame& frame, const cv::Mat& background_bgr,
                                            const MarkerDetectorConfig& config);

/// A rigid transform T (rotation and translation, no scale) minimising sum |T a_i - b_i|^2, by
/// Umeyama's method; at least 3 non-collinear points.
Pose FitRigidTransform(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

struct CalibrationConfig {
  Arm arm = Arm::kRight;
  /// Hand positions (grasp point, robot frame, m) the routine turns into joint configurations
  /// with the body's inverse kinematics; the hand points forward, its back (and marker) up.
  std::vector<Vec3> hand_positions = {
      {0.26, -0.20, 0.10}, {0.34, -0.20, 0.10}, {0.42, -0.20, 0.10}, {0.26, -0.05, 0.10},
      {0.34, -0.05, 0.10}, {0.42, -0.05, 0.10}, {0.30, -0.12, 0.20}, {0.40, -0.12, 0.20},
      {0.30, -0.25, 0.18}, {0.38, 0.0, 0.16},   {0.44, -0.15, 0.14}, {0.28, -0.15, 0.06}};
  /// The marker's centre in the hand frame (robot model knowledge), m.
  Vec3 marker_in_hand = {-0.07, 0.0, 0.032};
  double move_duration_s = 1.2;  ///< joint-space motion to each configuration
  double settle_s = 0.4;         ///< before the frame is taken
  MarkerDetectorConfig detector;

  void Read(YamlReader& reader);
};

struct CalibrationPoint {
  std::vector<double> q;            ///< the joint configuration
  Vec3 marker_robot = Vec3::Zero();  ///< from the kinematics
  bool detected = false;
  Vec3 marker_camera = Vec3::Zero();  ///< from the image
  int pixels = 0;
  double residual_m = 0;  ///< |T marker_camera - marker_robot| after the fit
};

struct CalibrationResult {
  bool ok = false;  ///< enough detections for a fit (>= 4)
  Pose T_robot_camera = Pose::Identity();
  double rms_residual_m = 0;
  double max_residual_m = 0;
  int detections = 0;
  std::vector<CalibrationPoint> points;
  std::string message;
};

/// Runs the routine: background frame with the hand at rest, then each configuration (only the
/// arm's joints move); the arm goes back to rest at the end. capture() returns the current frame of the camera calibrated.
CalibrationResult CalibrateCamera(body::RobotBody& body, const std::function<RgbdFrame()>& capture,
                                  const CalibrationConfig& config, TimeObserver& observer);

nlohmann::json ToJson(const CalibrationResult& result);

}  // namespace macsi::action
