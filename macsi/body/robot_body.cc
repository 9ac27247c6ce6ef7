#include "macsi/body/robot_body.h"

#include <algorithm>
#include <cmath>

namespace macsi::body {

Quat TopDownHandOrientation(double yaw_rad) {
  // columns: hand x (fingers) down, hand y (closing axis) horizontal at yaw from the robot's y,
  // hand z = x × y
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  Mat3 R;
  R.col(0) = Vec3(0, 0, -1);
  R.col(1) = Vec3(-s, c, 0);
  R.col(2) = Vec3(c, s, 0);
  return Quat(R);
}

double MinimumJerk(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  return t * t * t * (10 + t * (-15 + 6 * t));
}

double MinimumJerkRate(double tau) {
  if (tau <= 0 || tau >= 1) return 0;
  return 30 * tau * tau * (1 - tau) * (1 - tau);
}

}  // namespace macsi::body
