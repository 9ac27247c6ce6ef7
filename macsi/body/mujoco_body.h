#pragma once
/// The simulated humanoid's body: RobotBody over the MuJoCo world (macsi/sim/world.h).
///
/// A low-level controller runs before every physics step (a pre-step hook of the world, so it
/// runs whoever steps the world): it advances the minimum-jerk joint references, turns Cartesian
/// hand references into joint references by damped least-squares differential inverse
/// kinematics on MuJoCo's site Jacobians (mj_jacSite; joint limits clipped with a margin, null
/// space pulled towards a comfortable posture), and sends them to the position servos of the
/// joints together with gravity, Coriolis and joint-damping compensation (qfrc_applied). The
/// body is moved only by its actuators.
///
/// Sensing: joint encoders; hand poses and velocities from forward kinematics of the measured
/// joints; wrist forces from the force sensors at the wrists minus the model's prediction of the
/// force that the hand's own weight and motion need (what remains is the external force the
/// environment applies on the hand), low-pass filtered; pad touch from the touch sensors.

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "macsi/body/robot_body.h"
#include "macsi/sim/world.h"

namespace macsi {
class YamlReader;
}

namespace macsi::body {

struct MujocoBodyConfig {
  /// Whether the arm reaching by Cartesian targets also uses the torso (yaw, pitch).
  bool use_torso_for_reaching = true;
  /// Joint-space weight of the torso relative to the arm joints in the inverse kinematics
  /// (smaller: the torso moves less).
  double torso_weight = 0.25;
  /// How orientation errors count against position errors in the IK, metres per radian.
  double orientation_weight_m_per_rad = 0.15;
  /// Weight of the rotation about the closing axis in closing-axis targets (0: free, 1: held
  /// like the other axes).
  double free_axis_weight = 0.1;
  /// Damping of the least-squares solution (metres).
  double damping = 0.03;
  /// Gain of the null-space pull towards the comfortable posture (fraction per IK step).
  double null_space_gain = 0.002;
  /// The comfortable arm posture the null space pulls towards (shoulder pitch, roll, yaw,
  /// elbow, wrist prosupination, pitch, yaw; rad; the right arm mirrors it).
  std::array<double, 7> arm_comfort = {-0.5, 0.25, 0.0, -1.3, 0.0, 0.0, 0.0};
  /// Joints within this distance of a limit are pushed away from it in the null space, rad.
  double limit_avoidance_rad = 0.25;
  /// Joint references stay this far inside the joint limits, rad.
  double joint_limit_margin_rad = 0.03;
  /// Largest joint reference speed the Cartesian controller may command, rad/s.
  double max_joint_speed_rad_s = 4.0;
  /// Tolerances under which CheckReach calls a pose reachable.
  double reach_position_tolerance_m = 0.01;
  double reach_orientation_tolerance_rad = 0.2;
  /// Iterations of CheckReach's inverse kinematics.
  int reach_iterations = 300;
  /// Time constant of the wrist force low-pass filter, s.
  double force_filter_s = 0.01;
  /// Closing a hand (aperture 0) drives its fingers this far beyond closed (m), so that the
  /// grip force saturates at the actuator's force limit whatever the object's width.
  double grip_overdrive_m = 0.03;

  /// Reads the keys above; unknown keys are an error.
  void Read(YamlReader& reader);
};

class MujocoBody final : public RobotBody {
 public:
  /// Attaches to a world (which must outlive the body): installs the low-level controller and
  /// holds the robot's current posture.
  explicit MujocoBody(sim::World& world, const MujocoBodyConfig& config = {});
  ~MujocoBody() override;
  MujocoBody(const MujocoBody&) = delete;
  MujocoBody& operator=(const MujocoBody&) = delete;

  Proprioception Sense() const override;
  double time() const override;
  const std::vector<JointInfo>& joints() const override;
  int JointIndex(const std::string& name) const override;
  std::vector<int> ArmJoints(Arm arm) const override;
  Pose HeadCameraPose() const override;
  std::vector<double> HomePosture() const override;

  void MoveJoints(const std::vector<int>& joints, const std::vector<double>& q, double duration_s) override;
  void MoveHand(Arm arm, const Pose& target, double duration_s,
                HandConstraint constraint = HandConstraint::kPose) override;
  void MoveHandVelocity(Arm arm, const Vec3& velocity, double ramp_s,
                        HandConstraint constraint = HandConstraint::kPose) override;
  void SetAperture(Arm arm, double aperture, double duration_s) override;
  void LookAt(const Vec3& point, double duration_s) override;
  void Stop(Arm arm) override;
  bool IsMoving(Arm arm) const override;
  Pose HandReference(Arm arm) const override;
  double HandTrackingError(Arm arm) const override;
  ReachCheck CheckReach(Arm arm, const Pose& target,
                        HandConstraint constraint = HandConstraint::kPose) const override;
  void Advance(double seconds) override;

  /// Forgets every motion and holds the posture the world's servos are commanded to now: call
  /// after World::RestoreState (a snapshot taken while the robot held still continues exactly).
  void Resync();

  const MujocoBodyConfig& config() const;
  sim::World& world();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace macsi::body
