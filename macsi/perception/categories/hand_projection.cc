#include "macsi/perception/categories/hand_projection.h"

namespace macsi::perception {

std::array<std::optional<ProjectedHand>, 2> ProjectHands(const Proprioception& proprioception,
                                                         const CameraModel& camera) {
  std::array<std::optional<ProjectedHand>, 2> out;
  const Pose T_camera_robot = camera.T_robot_camera.inverse();
  const CameraIntrinsics& k = camera.intrinsics;
  for (Arm arm : {Arm::kLeft, Arm::kRight}) {
    const HandState& h = proprioception.hand(arm);
    const Vec3 p = T_camera_robot * h.pose.translation();
    if (p.z() <= 1e-3) continue;
    const Vec3 v = T_camera_robot.linear() * h.linear_velocity;
    ProjectedHand ph;
    ph.arm = arm;
    ph.pixel = k.Project(p);
    ph.depth_m = p.z();
    const double z2 = p.z() * p.z();
    ph.velocity_px_s = Vec2(k.fx * (v.x() * p.z() - p.x() * v.z()) / z2, k.fy * (v.y() * p.z() - p.y() * v.z()) / z2);
    ph.in_image = ph.pixel.x() >= 0 && ph.pixel.y() >= 0 && ph.pixel.x() < k.width && ph.pixel.y() < k.height;
    out[static_cast<int>(arm)] = ph;
  }
  return out;
}

}  // namespace macsi::perception
