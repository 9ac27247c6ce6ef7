#pragma once
/// What the caregiver, a human who sees the table, knows of it: where each object is and whether
/// it rests on the table. Used only by sim/ and caregiver/ (never by the robot's modules; the
/// build checks it).

#include <string>

#include "macsi/common/geometry.h"
#include "macsi/sim/scene.h"
#include "macsi/sim/world.h"

namespace macsi::sim {

class WorldQuery {
 public:
  explicit WorldQuery(const World& world) : world_(world) {}

  /// Pose of an object's root body in the robot frame.
  Pose ObjectPose(const std::string& id) const;
  /// Linear speed of the object's root body, m/s.
  double ObjectSpeed(const std::string& id) const;
  /// True when the object lies within the table top (not on the storage shelf or in a hand).
  bool IsOnTable(const std::string& id) const;
  /// Half-height of the object's bounding box above its lowest point in its current pose, m.
  double ObjectTopHeight(const std::string& id) const;

  const World& world() const { return world_; }

 private:
  const World& world_;
};

}  // namespace macsi::sim
