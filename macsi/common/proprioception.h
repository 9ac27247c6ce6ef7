#pragma once
/// What the robot knows of its own body: joint encoders, hand poses and forces, time.

#include <string>
#include <vector>

#include "macsi/common/geometry.h"

namespace macsi {

enum class Arm { kLeft = 0, kRight = 1 };
inline const char* ArmName(Arm a) { return a == Arm::kLeft ? "left" : "right"; }

/// The robot's senses of one hand.
struct HandState {
  Pose pose = Pose::Identity();     ///< palm frame in the robot frame (x: fingers' direction)
  Vec3 linear_velocity = Vec3::Zero();   ///< m/s, robot frame
  Vec3 angular_velocity = Vec3::Zero();  ///< rad/s, robot frame
  Vec3 wrist_force = Vec3::Zero();  ///< external force at the wrist sensor, N, robot frame
  double finger_aperture = 0;       ///< 0 = closed, 1 = fully open
  double finger_touch_left = 0;     ///< normal force sensed by each finger pad, N
  double finger_touch_right = 0;
};

/// One reading of the robot's proprioception.
struct Proprioception {
  double time_s = 0;                    ///< seconds since the start of the run
  std::vector<std::string> joint_names;  ///< fixed order for q and qd
  std::vector<double> q;                ///< joint angles, rad
  std::vector<double> qd;               ///< joint velocities, rad/s
  HandState hands[2];                   ///< indexed by Arm

  const HandState& hand(Arm a) const { return hands[static_cast<int>(a)]; }
};

}  // namespace macsi
