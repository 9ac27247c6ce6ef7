#pragma once
/// The robot's workspace seen in depth: the table plane (fitted robustly, re-estimated when the
/// camera moves or the fit stops explaining the depth) and the mask of what lies on or above it,
/// near enough to matter. Regions far from the workspace are ignored, as in the paper (§II-D).

#include <optional>

#include <opencv2/core.hpp>

#include "macsi/common/random.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/motion/plane_fit.h"

namespace macsi::perception {

struct WorkspaceConfig {
  PlaneFitConfig plane;
  /// Points down to this height below the plane still belong to the workspace (noise), metres.
  double min_height_m = -0.02;
  /// Points higher above the plane are ignored (the caregiver's face, the robot's head), metres.
  double max_height_m = 0.6;
  /// Points farther along the optical axis are ignored, metres.
  double max_depth_m = 2.5;
  /// Re-fit when fewer than this share of the last fit's inlier pixels still lie on the plane.
  double refit_min_support = 0.6;
  /// Re-fit when the camera pose (T_robot_camera) moved by more than this since the last fit.
  double refit_camera_translation_m = 0.005;
  double refit_camera_rotation_deg = 0.5;
  /// Re-fit at least every n frames (0 = only when needed).
  int refit_period_frames = 0;
  /// Without a known camera pose, planes within this angle of the image's up direction (-y of
  /// the optical frame) are taken as table candidates, degrees. 180 disables the prior.
  double unknown_pose_max_tilt_deg = 60;
  /// Small depth holes (Kinect dropouts) are filled up to this radius before use, pixels.
  int fill_holes_radius_px = 3;

  template <typename A>
  void Serialize(A* a) {
    a->Visit("plane", &plane);
    a->Visit("min_height_m", &min_height_m);
    a->Visit("max_height_m", &max_height_m);
    a->Visit("max_depth_m", &max_depth_m);
    a->Visit("refit_min_support", &refit_min_support);
    a->Visit("refit_camera_translation_m", &refit_camera_translation_m);
    a->Visit("refit_camera_rotation_deg", &refit_camera_rotation_deg);
    a->Visit("refit_period_frames", &refit_period_frames);
    a->Visit("unknown_pose_max_tilt_deg", &unknown_pose_max_tilt_deg);
    a->Visit("fill_holes_radius_px", &fill_holes_radius_px);
  }
};

/// The robot's up direction (+z of the robot frame) in the camera optical frame, or nullopt when
/// the camera pose is unknown (an identity T_robot_camera, what sources without a calibrated
/// pose provide).
std::optional<Vec3> UpInCamera(const CameraModel& camera);

class Workspace {
 public:
  explicit Workspace(const WorkspaceConfig& config);

  /// Updates the table estimate if needed and computes this frame's masks. Frames without depth
  /// leave the whole image in the workspace.
  void Update(const RgbdFrame& frame);

  /// Forces a re-fit on the next Update (e.g. when the caller knows the head moved).
  void Invalidate() { needs_fit_ = true; }

  /// The current table plane fit (camera optical frame), if any.
  const std::optional<PlaneFit>& table() const { return table_; }
  /// The table plane in the robot frame (when a plane is known).
  std::optional<Plane> TableInRobot(const CameraModel& camera) const;
  /// Number of plane fits performed so far.
  int num_fits() const { return num_fits_; }

  /// CV_8U, 255 where the pixel is in the workspace: valid depth, nearer than max_depth_m, height
  /// above the table within [min_height_m, max_height_m] (any height when no table is known),
  /// plus small depth holes surrounded by workspace. All 255 without depth.
  const cv::Mat& mask() const { return mask_; }
  /// CV_32F height above the table plane, metres; NaN where unknown.
  const cv::Mat& height() const { return height_; }
  /// CV_8U, 255 on table pixels (within the plane's inlier band) of this frame.
  const cv::Mat& table_mask() const { return table_mask_; }
  /// The depth used (small holes filled), CV_32F metres; empty without depth.
  const cv::Mat& depth() const { return depth_; }

 private:
  bool NeedsFit(const RgbdFrame& frame) const;
  void Fit(const RgbdFrame& frame);
  double Support(const RgbdFrame& frame) const;

  WorkspaceConfig config_;
  Rng rng_;
  std::optional<PlaneFit> table_;
  Pose fit_camera_pose_ = Pose::Identity();
  int64_t fit_frame_ = 0;
  int64_t frames_ = 0;
  int num_fits_ = 0;
  bool needs_fit_ = true;
  std::vector<cv::Point> support_pixels_;  // inlier pixels of the last fit, to check its support
  cv::Mat mask_, height_, table_mask_, depth_;
};

}  // namespace macsi::perception
