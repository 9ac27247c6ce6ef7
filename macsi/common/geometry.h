#pragma once
/// Geometry conventions shared by every module.
///
/// The robot frame: origin at the robot's waist, x forward (towards the caregiver), y to the
/// robot's left, z up, metres. Cameras use the OpenCV optical frame (x right, y down, z forward);
/// a camera pose is stored as T_robot_camera, the transform taking camera coordinates to robot
/// coordinates.

#include <array>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace macsi {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;
using Pose = Eigen::Isometry3d;

/// A 4x4 transform as 16 numbers in row-major order (the on-disk form in camera.json).
inline std::array<double, 16> ToRowMajor(const Pose& T) {
  std::array<double, 16> a{};
  const Mat4 m = T.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) a[r * 4 + c] = m(r, c);
  return a;
}

inline Pose FromRowMajor(const std::array<double, 16>& a) {
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = a[r * 4 + c];
  Pose T;
  T.matrix() = m;
  return T;
}

/// Rotation about z by yaw radians.
inline Quat YawQuat(double yaw) { return Quat(Eigen::AngleAxisd(yaw, Vec3::UnitZ())); }

/// Yaw (rotation about z, radians) of a rotation's x axis projected on the horizontal plane.
inline double YawOf(const Mat3& R) {
  return std::atan2(R(1, 0), R(0, 0));
}

}  // namespace macsi
