#pragma once
/// The RGB-D frame every source (simulated camera, image folder, video, recorded session)
/// produces and every perception module consumes.

#include <filesystem>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "macsi/common/geometry.h"

namespace macsi {

/// Pinhole intrinsics in pixels. Pixel (u, v) has its centre at integer coordinates.
struct CameraIntrinsics {
  double fx = 0, fy = 0;  ///< focal lengths, pixels
  double cx = 0, cy = 0;  ///< principal point, pixels
  int width = 0, height = 0;

  /// Projects a point in the camera optical frame (metres) to pixel coordinates.
  Vec2 Project(const Vec3& p_camera) const {
    return {fx * p_camera.x() / p_camera.z() + cx, fy * p_camera.y() / p_camera.z() + cy};
  }
  /// Back-projects pixel (u, v) at depth z (metres along the optical axis).
  Vec3 BackProject(double u, double v, double z) const {
    return {(u - cx) * z / fx, (v - cy) * z / fy, z};
  }
  bool operator==(const CameraIntrinsics&) const = default;
};

/// A calibrated camera: intrinsics plus its pose in the robot frame.
struct CameraModel {
  CameraIntrinsics intrinsics;
  Pose T_robot_camera = Pose::Identity();  ///< camera optical frame -> robot frame
};

/// One RGB-D frame.
struct RgbdFrame {
  cv::Mat bgr;    ///< CV_8UC3 colour image in OpenCV's BGR channel order
  cv::Mat depth;  ///< CV_32F metric depth along the optical axis, metres; 0 = no depth
  CameraModel camera;
  double time_s = 0;  ///< acquisition time, seconds (simulated time for the simulator)
  int64_t index = 0;  ///< frame number within its source

  bool has_depth() const { return !depth.empty(); }
};

/// camera.json: {fx, fy, cx, cy, width, height, T_robot_camera: 16 numbers row-major}.
/// T_robot_camera is optional on read (identity when absent).
void WriteCameraJson(const std::filesystem::path& path, const CameraModel& camera);
CameraModel ReadCameraJson(const std::filesystem::path& path);

/// Depth on disk: 16-bit PNG in millimetres, 0 = no depth. Depths beyond 65.535 m become 0.
cv::Mat DepthToMillimetres(const cv::Mat& depth_m);
cv::Mat DepthFromMillimetres(const cv::Mat& depth_mm);
void WriteDepthPng(const std::filesystem::path& path, const cv::Mat& depth_m);
cv::Mat ReadDepthPng(const std::filesystem::path& path);

/// A false-colour rendering of metric depth for humans (near = warm), invalid pixels black.
cv::Mat DepthVisualisation(const cv::Mat& depth_m, double near_m = 0, double far_m = 0);

/// Writes rgb.png, depth.png, depth_vis.png and camera.json into dir (created if needed).
void WriteRgbdFrame(const std::filesystem::path& dir, const RgbdFrame& frame);
/// Reads the files WriteRgbdFrame writes; depth.png and camera.json are optional.
RgbdFrame ReadRgbdFrame(const std::filesystem::path& dir);

}  // namespace macsi
