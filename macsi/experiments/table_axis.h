#pragma once
/// The long axis of an object's footprint on the table, from the 3-D points of its visible
/// surface: what the robot's perception tells of an object's orientation on the table, used to
/// aim a grasp across the object and to tell the pushes that hit it end-on from those that hit
/// its long side (experiment III-A).

#include <optional>
#include <vector>

#include "macsi/common/geometry.h"

namespace macsi::experiments {

/// The principal direction of a set of points' x, y (robot frame), and how elongated they are.
struct TableAxis {
  /// The long axis's heading from the robot's x towards its y, radians in (−π/2, π/2].
  double heading_rad = 0;
  /// The angle between the long axis and the push-left direction (+y), degrees in [0, 90]: 0 when
  /// the hand pushes the object end-on, 90 when it pushes the object's long side.
  double to_push_deg = 0;
  /// sqrt(λ1 / λ2) of the points' 2 × 2 covariance, ≥ 1 (1: no preferred direction).
  double elongation = 1;
};

/// The axis of a set of robot-frame points (their z ignored); nullopt for fewer than 3 points or
/// points that are all one (their spread on the table below a micrometre).
std::optional<TableAxis> TableAxisOf(const std::vector<Vec3>& points);

/// Footprints this elongated (sqrt of the eigenvalue ratio) have an axis worth acting on: a lying
/// soda can is about 1.8, a toy car 2, a ball 1.
inline constexpr double kElongated = 1.3;

/// The yaw of a pinch grasp (the direction of the pads' closing axis from the robot's y, as the
/// action chains take it) that closes across the footprint's long axis, so the pads meet its
/// narrow side; 0 (closing along y) for a footprint that is not elongated or not measured.
double GraspYawAcross(const std::optional<TableAxis>& axis);

}  // namespace macsi::experiments
