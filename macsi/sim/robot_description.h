#pragma once
/// Names and the home posture of the simulated humanoid (assets/world.xml), and where the
/// caregiver keeps objects off the table.

#include <array>
#include <string_view>

#include <mujoco/mujoco.h>

#include "macsi/common/geometry.h"

namespace macsi::sim {

/// The robot's actuated joints, in the order of the body interface's joint vectors.
inline constexpr std::array<std::string_view, 20> kRobotJoints = {
    "torso_yaw",      "torso_pitch",      "neck_pan",        "neck_tilt",
    "l_shoulder_pitch", "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",
    "l_wrist_prosup", "l_wrist_pitch",    "l_wrist_yaw",     "l_finger_a",
    "r_shoulder_pitch", "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",
    "r_wrist_prosup", "r_wrist_pitch",    "r_wrist_yaw",     "r_finger_a",
};

/// Home posture (rad; fingers in m of opening per finger): torso slightly leaning forward, head
/// looking down at the table, upper arms out to the sides, forearms raised, hands open and
/// pointing forward about 0.24 m above the table beside the workspace (grasp points at
/// x 0.24, y ±0.26), clear of objects rolling across the table.
inline constexpr std::array<double, 20> kHomePosture = {
    0.0, 0.1, 0.0, 0.6,             //
    0.1, 0.5, 0.3, -2.1, 0.0, 0.4, 0.0, 0.05,  //
    0.1, 0.5, 0.3, -2.1, 0.0, 0.4, 0.0, 0.05,
};

/// Storage shelf slot k (robot frame x, y on z = 0), out of the overhead sensor's view.
inline Vec2 StorageSlot(int k) {
  const int row = k % 2, col = k / 2;
  return {1.33 + 0.2 * row, -0.84 + 0.24 * col};
}

/// Sets qpos and position-actuator targets of the robot to the home posture, hands open.
void SetHomePosture(const mjModel* m, mjData* d);

}  // namespace macsi::sim
