#pragma once
/// The robot's hands as the camera should see them: proprioceptive hand positions and velocities
/// (robot frame) projected through the camera model into image positions and image velocities.

#include <array>
#include <optional>

#include "macsi/common/geometry.h"
#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"

namespace macsi::perception {

/// One hand in the image.
struct ProjectedHand {
  Arm arm = Arm::kLeft;
  Vec2 pixel = Vec2::Zero();            ///< projected palm position (u, v), pixels
  Vec2 velocity_px_s = Vec2::Zero();    ///< image velocity of that point, pixels per second
  double depth_m = 0;                   ///< along the optical axis
  bool in_image = false;                ///< the pixel lies inside the image
};

/// Projects both hands (indexed by Arm); a hand behind the camera gives nullopt.
/// The image velocity is the derivative of the pinhole projection applied to the hand's linear
/// velocity expressed in the camera frame.
std::array<std::optional<ProjectedHand>, 2> ProjectHands(const Proprioception& proprioception,
                                                         const CameraModel& camera);

}  // namespace macsi::perception
