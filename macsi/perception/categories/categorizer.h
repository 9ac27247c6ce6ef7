#pragma once
/// Robot parts, human parts and manipulable objects (paper §II-D, Fig. 4), from motion and
/// proprioception only, never from colour.
///
/// For every entity the categoriser accumulates, over the frames where the entity is alone (not
/// connected to another entity):
/// - how long it moved on its own and how long it stood still;
/// - per robot hand, the correlation between the entity's image velocity and the hand's image
///   velocity predicted from proprioception (hand velocity projected through the camera model),
///   and the mutual information between "the entity moves" and "the hand moves".
/// An entity that moved on its own and whose motion follows a hand is a robot part; one that moved
/// on its own without following the robot is a human part; one that stood still when alone and
/// moved only while connected to a robot or human part is an object. "Connected" here means moving
/// in one group with a partner that moves too. Connections (r+o, h+o) come
/// from the tracker: entities moving together and touching.

#include <map>
#include <optional>

#include "macsi/common/proprioception.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/perception/motion/scene_entities.h"

namespace macsi::perception {

struct CategorizerConfig {
  double half_life_s = 4.0;          ///< memory of the correlation and mutual-information evidence
  double moving_speed_px_s = 20;     ///< image speed above which an entity or a hand moves
  double min_self_motion_s = 0.4;    ///< an entity that moved alone this long is a robot or human part
  double min_still_s = 0.3;          ///< an entity that stood still alone this long may be an object
  double robot_correlation = 0.6;    ///< velocity correlation with a hand above which: robot part
  double robot_mutual_information = 0.25;  ///< normalised MI of the moving states above which: robot
  double post_contact_grace_s = 1.5; ///< motion this soon after a connection is not self-motion (an
                                     ///< object rolling on after a push)

  template <typename A>
  void Serialize(A* a) {
    a->Visit("half_life_s", &half_life_s);
    a->Visit("moving_speed_px_s", &moving_speed_px_s);
    a->Visit("min_self_motion_s", &min_self_motion_s);
    a->Visit("min_still_s", &min_still_s);
    a->Visit("robot_correlation", &robot_correlation);
    a->Visit("robot_mutual_information", &robot_mutual_information);
    a->Visit("post_contact_grace_s", &post_contact_grace_s);
  }
};

/// The statistics behind one entity's category (for inspection and tests).
struct EntityEvidence {
  double self_motion_s = 0;     ///< moved while alone (outside the post-contact grace)
  double still_alone_s = 0;     ///< stood still while alone
  double moved_connected_s = 0; ///< moved while connected to another entity
  double last_connected_s = -1e9;  ///< time of the last connection
  /// Per hand (indexed by Arm), exponentially decayed sums over the alone frames.
  double sum_eh[2] = {0, 0}, sum_ee[2] = {0, 0}, sum_hh[2] = {0, 0};
  double joint[2][2][2] = {};   ///< [hand][entity moves][hand moves] decayed durations
  EntityCategory category = EntityCategory::kUnknown;
  double confidence = 0;

  /// Correlation in [-1, 1] between the entity's and the hand's image velocities.
  double Correlation(Arm hand) const;
  /// Mutual information of the moving states, normalised by the smaller entropy, in [0, 1];
  /// nullopt while one of the two has (almost) always been in the same state, which makes the
  /// information undefined (e.g. a hand that moved all the time the entity was in view).
  std::optional<double> MutualInformation(Arm hand) const;
};

class Categorizer {
 public:
  explicit Categorizer(const CategorizerConfig& config);

  /// Updates the evidence with this frame and writes category and confidence into the scene's
  /// entities. `proprioception` may be null (no robot: every mover is a human part); `camera`
  /// projects the hands (its pose must be the calibrated T_robot_camera).
  void Update(SceneEntities* scene, const Proprioception* proprioception, const CameraModel& camera);

  /// The evidence for an entity, or null when it was never seen.
  const EntityEvidence* Evidence(int id) const;

 private:
  void Decide(EntityEvidence* ev) const;

  CategorizerConfig config_;
  std::map<int, EntityEvidence> evidence_;
  std::optional<double> last_time_s_;
};

}  // namespace macsi::perception
