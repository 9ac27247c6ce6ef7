#pragma once
/// The robot body interface: what the action layer senses of the robot and how it commands it.
///
/// One implementation drives the simulated humanoid (macsi/body/mujoco_body.h); a real robot
/// would be another. Every quantity is in the robot frame (origin at the waist, x forward, y to
/// the robot's left, z up; metres, radians, seconds, newtons).
///
/// The hand frame of each hand (HandState::pose, the Cartesian targets): origin at the grasp
/// point between the two finger pads; x along the fingers (from the palm to the finger tips);
/// y along the axis on which the pads close; z = x × y (the back of the hand's thickness).
/// TopDownHandOrientation() gives the orientation of a hand pointing down at the table.
///
/// Commands are motions the body's low-level controller executes while time passes (Advance):
/// they start from the current reference, follow minimum-jerk profiles, and replace any motion
/// the same joints were doing. Nothing here teleports: the body moves only through its joints.

#include <optional>
#include <string>
#include <vector>

#include "macsi/common/geometry.h"
#include "macsi/common/proprioception.h"

namespace macsi::body {

/// One actuated joint: its name and position limits (rad; m for a finger slide).
struct JointInfo {
  std::string name;
  double lower = 0;
  double upper = 0;
};

/// Which part of a hand pose a Cartesian target constrains.
enum class HandConstraint {
  kPose,         ///< position and full orientation
  /// Position and the direction of the closing axis (hand y, either sign): the rotation about
  /// that axis is left to the arm's comfort. A two-pad hand grips the same way whatever that
  /// rotation, so grasps and pushes use this.
  kClosingAxis,
};

/// The answer of an inverse-kinematics query: how close a hand can come to a pose.
struct ReachCheck {
  bool reachable = false;         ///< both errors below the body's tolerances
  double position_error_m = 0;    ///< distance from the target to the closest reachable pose
  double orientation_error_rad = 0;  ///< of the constrained part of the orientation
  Pose closest = Pose::Identity();  ///< the closest hand pose found, robot frame
  std::vector<double> q;            ///< the joint configuration reaching it (all joints)
};

/// The orientation of a hand pointing down (fingers towards -z) whose pads close along the
/// horizontal direction at yaw_rad from the robot's y axis (yaw 0: pads close along y).
Quat TopDownHandOrientation(double yaw_rad);

/// Minimum-jerk profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 for tau in [0, 1] (clamped).
double MinimumJerk(double tau);
/// Its derivative ds/dtau.
double MinimumJerkRate(double tau);

class RobotBody {
 public:
  virtual ~RobotBody() = default;

  // ---- senses ----
  /// The current proprioception: joint angles and velocities, both hands' poses, velocities,
  /// external wrist forces (the hand's own weight and inertia compensated), pad touch, aperture.
  virtual Proprioception Sense() const = 0;
  /// Seconds since the start of the run (the clock of Proprioception::time_s).
  virtual double time() const = 0;
  /// The actuated joints, in the order of Proprioception::q.
  virtual const std::vector<JointInfo>& joints() const = 0;
  /// Index of a joint by name; throws macsi::Error for an unknown name.
  virtual int JointIndex(const std::string& name) const = 0;
  /// The indices of an arm's joints (shoulder to wrist, without the fingers).
  virtual std::vector<int> ArmJoints(Arm arm) const = 0;
  /// Pose of the head camera's optical frame (x right, y down, z forward) in the robot frame,
  /// from the measured joints (the robot's own kinematics, not a calibration).
  virtual Pose HeadCameraPose() const = 0;
  /// The rest posture (all joints), with the hands open.
  virtual std::vector<double> HomePosture() const = 0;

  // ---- commands ----
  /// Moves the joints listed (indices into joints()) to q (one value per listed joint) along a
  /// minimum-jerk profile lasting duration_s. Targets are clipped to the joint limits.
  virtual void MoveJoints(const std::vector<int>& joints, const std::vector<double>& q,
                          double duration_s) = 0;
  /// Moves a hand to a pose (hand frame, robot frame) along a straight line with a
  /// minimum-jerk profile and an interpolated orientation lasting duration_s; the arm's joints
  /// (and the torso, when the body uses it for reaching) follow by inverse kinematics.
  virtual void MoveHand(Arm arm, const Pose& target, double duration_s,
                        HandConstraint constraint = HandConstraint::kPose) = 0;
  /// Moves a hand at a constant linear velocity (m/s, robot frame), keeping its orientation;
  /// the velocity changes smoothly from the current one over ramp_s. A zero velocity brings the
  /// hand to rest; the motion then ends. The constraint says which part of the orientation is
  /// held (kClosingAxis lets the arm turn the hand about its closing axis to stay in reach).
  virtual void MoveHandVelocity(Arm arm, const Vec3& velocity, double ramp_s,
                                HandConstraint constraint = HandConstraint::kPose) = 0;
  /// Opens or closes a hand to aperture in [0 closed, 1 open] over duration_s. Closing on an
  /// object squeezes it with the hand's grip force.
  virtual void SetAperture(Arm arm, double aperture, double duration_s) = 0;
  /// Turns the head (and its camera) to fixate a point, over duration_s.
  virtual void LookAt(const Vec3& point, double duration_s) = 0;
  /// Stops an arm where it is now: its reference becomes the measured posture (a reflex).
  virtual void Stop(Arm arm) = 0;

  /// True while an arm (its joints or its hand) is following a commanded motion.
  virtual bool IsMoving(Arm arm) const = 0;
  /// The hand pose the controller is commanding now (robot frame, hand frame): where the hand
  /// is going, a little ahead of the measured pose while it moves.
  virtual Pose HandReference(Arm arm) const = 0;
  /// Distance between the hand's commanded Cartesian reference and where the arm's
  /// kinematics can put it (m): large when the target is out of reach.
  virtual double HandTrackingError(Arm arm) const = 0;

  /// Inverse kinematics without motion, from the current posture: how close the hand can come
  /// to a pose. Bounded time.
  virtual ReachCheck CheckReach(Arm arm, const Pose& target,
                                HandConstraint constraint = HandConstraint::kPose) const = 0;

  /// Lets seconds of time pass while the controllers run.
  virtual void Advance(double seconds) = 0;
};

}  // namespace macsi::body
