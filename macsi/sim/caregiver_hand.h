#pragma once
/// The caregiver's hand: the kinematic (mocap) hand and forearm of world.xml moved along smooth,
/// human-like minimum-jerk trajectories by a pre-step controller, and a contact-gated attachment
/// to grasp objects.
///
/// Motion. Commands are queued and executed one after another by a pre-step hook, whoever steps
/// the world: each segment moves a control point of the hand (the hand origin, or a point fixed
/// in the hand such as a held object's centre) from where the previous segment ended to a target
/// pose with the minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 in position and
/// (slerp) orientation: zero velocity and acceleration at both ends, straight Cartesian paths, a
/// bell-shaped speed profile, as in human reaching (Flash & Hogan 1985).
///
/// Contact-gated attachment (grasp). Grasp(object) succeeds only while one of the hand's geoms
/// touches the object in the current contact list; it then activates the object's weld to the
/// hand (equality `attach_caregiver_hand_<id>`) with the relative pose they have at that moment,
/// so the object is held where it was touched. While it holds an object the hand's geoms do not
/// collide (fingers closed around a toy would otherwise fight the weld); the held object still
/// collides with the table, the robot and other objects. The relative pose may be changed
/// smoothly while held (the fingers turning the toy). Release() deactivates the weld: the object
/// falls the few millimetres it was held above the table and settles physically. The hand's
/// collisions come back as soon as none of its geoms overlaps an object. Object poses are never
/// written: objects move only through contacts and the weld.
///
/// Frames: robot frame (x forward towards the caregiver, y left, z up, metres). Hand frame: origin
/// at the palm centre; palm down, fingers along -x, forearm along +x (towards the caregiver's
/// body) when the hand pose is the identity rotation.
///
/// SaveState/RestoreState of the world capture the hand only between behaviours (hand at rest,
/// nothing held): the motion queue lives here.

#include <optional>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"
#include "macsi/common/rgbd_frame.h"
#include "macsi/sim/world.h"

namespace macsi::sim {

/// An axis-aligned box in the robot frame, metres.
struct Aabb {
  Vec3 lo = Vec3::Constant(1e9);
  Vec3 hi = Vec3::Constant(-1e9);

  bool empty() const { return lo.x() > hi.x(); }
  Vec3 centre() const { return 0.5 * (lo + hi); }
  Vec3 size() const { return hi - lo; }
  void Extend(const Vec3& p_lo, const Vec3& p_hi) {
    lo = lo.cwiseMin(p_lo);
    hi = hi.cwiseMax(p_hi);
  }
  /// True when the boxes, each grown by margin (m) on every side, intersect.
  bool Overlaps(const Aabb& o, double margin = 0) const {
    return (lo.array() - margin <= o.hi.array() + margin).all() &&
           (o.lo.array() - margin <= hi.array() + margin).all();
  }
};

/// The minimum-jerk time scaling s(tau) for tau in [0, 1] (clamped outside).
double MinimumJerk(double tau);

/// True if a sphere (centre in the robot frame, radius in m) intersects the view frustum of a
/// camera (its intrinsics and pose; the image's pixel edges bound the frustum).
bool SphereInView(const Vec3& centre, double radius, const CameraModel& camera);

struct CaregiverHandConfig {
  /// The hand's rest pose, out of the overhead sensor's view beyond the table's far edge.
  Vec3 rest_position{1.2, 0.0, 0.35};  ///< robot frame, m
  double rest_yaw_rad = 0.0;           ///< about the vertical
};

class CaregiverHand {
 public:
  /// Takes control of the world's caregiver hand (registers its pre-step hook); the world must
  /// outlive the hand. The hand starts where the world has it, holding nothing.
  explicit CaregiverHand(World& world, const CaregiverHandConfig& config = {});
  /// Releases any held object, restores the hand's collisions and removes the hook.
  ~CaregiverHand();
  CaregiverHand(const CaregiverHand&) = delete;
  CaregiverHand& operator=(const CaregiverHand&) = delete;

  // ---- motion (queued; executed by the pre-step hook) ----

  /// Moves the hand so that the control point (a pose in the hand frame; identity: the hand
  /// origin) reaches `target` (robot frame) in duration_s seconds along a minimum-jerk path.
  void MoveTo(const Pose& target, double duration_s, const Pose& control = Pose::Identity());
  /// As MoveTo, and meanwhile turns the held object smoothly to the relative pose
  /// T_hand_object (object root frame in the hand frame) with the same time scaling.
  void MoveToTurning(const Pose& target, double duration_s, const Pose& T_hand_object);
  /// A guarded move: as MoveTo (hand origin), but it stops as soon as a hand geom touches the
  /// object `id`; touched() then tells whether the contact happened.
  void MoveUntilTouch(const std::string& id, const Pose& target, double duration_s);
  /// Keeps the hand still for duration_s seconds.
  void Pause(double duration_s);
  /// True while queued motion remains.
  bool busy() const;
  /// Whether the last guarded move ended on contact.
  bool touched() const { return touched_; }

  // ---- grasp ----

  /// Contact-gated attachment: holds object id if a hand geom touches it now (contact list);
  /// returns false (and holds nothing) otherwise or if the hand already holds an object.
  bool Grasp(const std::string& id);
  /// Lets go of the held object (no-op when holding nothing).
  void Release();
  /// The object held, if any.
  const std::optional<std::string>& held() const { return held_; }
  /// True if a hand geom touches object id in the current contact list, or the hand holds it.
  bool Touching(const std::string& id) const;
  /// True while the hand's geoms collide (false while holding and until clear after release).
  bool collisions_enabled() const { return collisions_enabled_; }

  // ---- what the caregiver sees and knows of its own hand ----

  /// Current hand pose (robot frame), as commanded to the mocap body.
  Pose pose() const;
  /// The grasp point: where the hand holds a toy, in the hand frame (site caregiver_grasp).
  Vec3 grasp_point() const { return grasp_point_; }
  /// Height of the hand's lowest point below the hand origin when palm down, m (> 0).
  double finger_depth() const { return finger_depth_; }
  /// Relative pose of the held object (object root frame in the hand frame).
  Pose held_relative_pose() const;
  /// The rest pose of the configuration.
  Pose rest_pose() const;
  /// Bounding box of the hand's geoms if the hand were at pose hand (robot frame).
  Aabb BoundsAt(const Pose& hand) const;
  /// How many of the obstacles the hand would touch at pose hand, each grown by margin (m);
  /// the hand is modelled tightly (its fingers and forearm as chains of small spheres).
  int CountOverlaps(const Pose& hand, const std::vector<Aabb>& obstacles, double margin) const;
  /// True if any part of the hand (its geoms' bounding spheres) is inside the camera's view
  /// frustum (intrinsics and pose of the camera model).
  bool InView(const CameraModel& camera) const;
  /// As InView, for the hand at pose hand.
  bool InViewAt(const Pose& hand, const CameraModel& camera) const;

  // ---- world-side geometry a person sees: object shapes, the robot's body ----

  /// Bounding box of object id's collision geoms if its root frame had pose T_robot_object.
  Aabb ObjectBoundsAt(const std::string& id, const Pose& T_robot_object) const;
  /// Bounding box of object id's collision geoms now.
  Aabb ObjectBounds(const std::string& id) const;
  /// Bounding boxes of object id's collision geoms now, one per geom.
  std::vector<Aabb> ObjectGeomBounds(const std::string& id) const;
  /// Bounding boxes of the robot's geoms now (one per geom).
  std::vector<Aabb> RobotBounds() const;
  /// Bounding boxes, one per geom, of everything the hand and a held object should not bump
  /// into: the robot's geoms and the geoms of every object not listed in except.
  std::vector<Aabb> ObstacleBounds(const std::vector<std::string>& except) const;

  World& world() { return world_; }
  const World& world() const { return world_; }

 private:
  struct Segment;
  void Control();  // the pre-step hook
  void SetCollisions(bool on);
  bool HandOverlapsAnObject() const;
  int ObjectIndex(const std::string& id) const;
  /// Ids of object id's colliding geoms, in model order.
  std::vector<int> ObjectCollisionGeoms(const std::string& id) const;

  World& world_;
  CaregiverHandConfig config_;
  int hook_id_ = -1;
  int hand_body_ = -1;
  int mocap_id_ = -1;
  std::vector<int> hand_geoms_;
  std::vector<int> saved_contype_, saved_conaffinity_;
  Vec3 grasp_point_ = Vec3::Zero();
  double finger_depth_ = 0.05;
  std::vector<Segment> queue_;
  size_t next_segment_ = 0;
  bool touched_ = false;
  std::optional<std::string> held_;
  int held_index_ = -1;
  bool collisions_enabled_ = true;
  Pose commanded_ = Pose::Identity();
};

}  // namespace macsi::sim
