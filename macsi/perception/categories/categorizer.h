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
/// moved only while connected to a robot or human part is an object. A piece of the robot's arm
/// (the static segmenter cuts a resting arm into forearm, hand and fingers, which then move as
/// one group, each connected to the others) moves only connected too, but it follows the hand
/// whenever the hand moves: an entity that moved connected, follows a hand (correlation and
/// mutual information over all its frames, alone or connected) and was seen still, alone, during
/// only a small share of the time that hand moved in view (the first frames of a motion, before
/// its features register it) is a robot part. An object stood still while the hand approached it
/// (an object carried for much longer than the approach took would end up a robot part).
/// The robot also knows where its hands are: an entity seen, when alone, at the image position
/// and depth of a hand (proprioception projected through the camera model) in most of its frames
/// is a robot part even when it has not moved since it was found (an arm come back to rest and
/// segmented anew). An object the hand comes to take is at the hand for the few frames of the
/// grasp only. "Connected" here means moving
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
  /// An entity that came into view moving on its own (a piece of a body entering the image, not
  /// an object, which is first seen at rest or carried) is a robot or human part after moving
  /// alone this long, even if it then rests.
  double min_self_motion_born_moving_s = 0.2;
  double robot_correlation = 0.6;    ///< velocity correlation with a hand above which: robot part
  double robot_mutual_information = 0.25;  ///< normalised MI of the moving states above which: robot
  double post_contact_grace_s = 1.5; ///< motion this soon after a connection is not self-motion (an
                                     ///< object rolling on after a push)
  double hand_radius_m = 0.07;       ///< an entity pixel this close to a projected hand is at it
  double hand_depth_m = 0.15;        ///< ... if its surface is this close to the hand's depth
  double min_at_hand_s = 0.3;        ///< at a hand this long and for this share of its alone
  double at_hand_share = 0.8;        ///< frames: a robot part
  double max_still_while_hand_moves = 0.25;  ///< a connected mover that stood still alone this share
                                            ///< of the time a hand moved in view does not follow it
  /// A self-moving entity that moved while the robot's joints were all still for at most this
  /// share of its self-motion, and whose motion correlates with a hand at least at
  /// joint_robot_correlation, is a robot part (a piece of the arm segmented away from the hand
  /// follows the hand's image motion only loosely, but it never moves on its own). Needs joint
  /// velocities in the proprioception.
  double max_motion_robot_still = 0.15;
  double joint_robot_correlation = 0.3;
  double robot_still_joint_speed = 0.05;  ///< rad/s: every joint slower than this, the robot is still

  template <typename A>
  void Serialize(A* a) {
    a->Visit("half_life_s", &half_life_s);
    a->Visit("moving_speed_px_s", &moving_speed_px_s);
    a->Visit("min_self_motion_s", &min_self_motion_s);
    a->Visit("min_still_s", &min_still_s);
    a->Visit("min_self_motion_born_moving_s", &min_self_motion_born_moving_s);
    a->Visit("robot_correlation", &robot_correlation);
    a->Visit("robot_mutual_information", &robot_mutual_information);
    a->Visit("post_contact_grace_s", &post_contact_grace_s);
    a->Visit("hand_radius_m", &hand_radius_m);
    a->Visit("hand_depth_m", &hand_depth_m);
    a->Visit("min_at_hand_s", &min_at_hand_s);
    a->Visit("at_hand_share", &at_hand_share);
    a->Visit("max_still_while_hand_moves", &max_still_while_hand_moves);
    a->Visit("max_motion_robot_still", &max_motion_robot_still);
    a->Visit("joint_robot_correlation", &joint_robot_correlation);
    a->Visit("robot_still_joint_speed", &robot_still_joint_speed);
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
  /// The same over every visible frame, alone or connected (for pieces of the robot's arm).
  double all_eh[2] = {0, 0}, all_ee[2] = {0, 0}, all_hh[2] = {0, 0};
  double all_joint[2][2][2] = {};
  /// Per hand, how long that hand moved in view while the entity was visible, and how long of
  /// it the entity stood still alone, s.
  double hand_moves_s[2] = {0, 0}, still_while_hand_moves_s[2] = {0, 0};
  /// Visible alone, and of that time at the image position and depth of a hand, s.
  double alone_s = 0, at_hand_s = 0;
  /// Of self_motion_s: the time the robot's joint velocities were known, and of that the time
  /// every joint was still, s.
  double self_motion_joints_known_s = 0, self_motion_robot_still_s = 0;
  /// Seen for the first time moving alone (not with a partner).
  bool born_moving = false;
  bool seen = false;  ///< visible in at least one frame so far
  EntityCategory category = EntityCategory::kUnknown;
  double confidence = 0;

  /// Correlation in [-1, 1] between the entity's and the hand's image velocities (alone frames;
  /// all = every visible frame).
  double Correlation(Arm hand, bool all = false) const;
  /// Mutual information of the moving states, normalised by the smaller entropy, in [0, 1];
  /// nullopt while one of the two has (almost) always been in the same state, which makes the
  /// information undefined (e.g. a hand that moved all the time the entity was in view).
  std::optional<double> MutualInformation(Arm hand, bool all = false) const;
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
