#pragma once
/// The action server: runs an ActionRequest's chain on a robot body, step by step, watching
/// the robot's senses for the reflexes, while a TimeObserver lets the composition root render
/// frames and run perception as simulated time passes.
///
/// Reflexes (thresholds in ExecutorConfig):
///   contact       the environment resists the acting hand's motion with more than
///                 contact_force_n (the external wrist force against the hand's direction of
///                 motion: hitting the table, an unexpected obstacle); during a push stroke,
///                 where the object's resistance is expected, push_contact_force_n, or a change
///                 of contact_force_n upwards (the table); in any step a change of the external
///                 force above push_contact_force_n since the step began. The
///                 reflex_contact chain stops the arm, backs off upwards and rests;
///   object_lost   while carrying, a pad lost touch or the fingers closed (for lost_confirm_s):
///                 reflex_object_lost opens the hand and rests;
///   out_of_reach  a reach target the inverse kinematics cannot reach within tolerance (checked
///                 before moving), or a hand that cannot follow its path during a motion:
///                 reflex_out_of_reach rests;
///   grasp_failed  the fingers closed without both pads touching something.
/// After a reflex the action ends; the outcome says which reflex, when and in which step.
///
/// Grasp judgement uses only the robot's senses: pad touch and finger aperture.

#include <optional>
#include <string>
#include <vector>

#include "macsi/action/action.h"
#include "macsi/action/chain.h"
#include "macsi/action/speech.h"
#include "macsi/body/robot_body.h"
#include "macsi/common/time_observer.h"

namespace macsi {
class YamlReader;
}

namespace macsi::action {

struct ExecutorConfig {
  /// Simulated time between two checks of the senses (and observer ticks), s.
  double control_period_s = 0.01;
  /// Contact reflex: change of the external wrist force since the step began, N.
  double contact_force_n = 5.0;
  /// During a push stroke the object's resistance is expected: there the reflex needs this
  /// much (or contact_force_n upwards, the table); any step fires above it.
  double push_contact_force_n = 15.0;
  /// Out-of-reach: tolerances of the reach check before a motion and of the hand's tracking
  /// during it (m), and how long the tracking may exceed it (s).
  double tracking_tolerance_m = 0.03;
  double tracking_confirm_s = 0.05;
  /// A reach `best_effort: yes` whose target is out of reach by at most this much (m) goes to
  /// the closest reachable pose instead.
  double best_effort_m = 0.06;
  /// Default Cartesian speed of reaches given without a duration (m/s, the profile's mean
  /// speed) and the shortest motion, s.
  double reach_speed_m_s = 0.35;
  double min_motion_s = 0.3;
  /// Mean joint speed of `path: joint` reaches given without a duration, rad/s.
  double joint_speed_rad_s = 1.2;
  /// Time given to the servos to settle after a motion's reference ends, s.
  double settle_s = 0.08;
  /// Tilts (rad, fingers leaning from straight down about the closing axis) tried in order
  /// for `orientation: top_down` reaches, until one is reachable.
  std::vector<double> top_down_tilts_rad = {0.0, 0.35, 0.7, 1.0};
  /// Grasp: the least pad touch (N, each pad) and finger aperture (0..1) meaning "holding".
  double hold_min_touch_n = 0.3;
  double hold_min_aperture = 0.04;
  /// Grasp closing time and settling before the judgement, s.
  double grasp_close_s = 0.35;
  double grasp_settle_s = 0.25;
  /// How long the hold may be lost before the object_lost reflex fires, s.
  double lost_confirm_s = 0.06;
  /// Joint-space return to the rest posture, s.
  double home_duration_s = 1.0;
  /// Resistance (N, along the motion) that ends a reach `until: contact`.
  double until_contact_force_n = 1.5;
  /// Bound on any single step, beyond its planned duration, s (a step never runs forever).
  double step_timeout_margin_s = 3.0;
  SpeechConfig speech;

  /// Reads the keys above (`speech` as a map); unknown keys are an error.
  void Read(YamlReader& reader);
};

class ActionExecutor {
 public:
  /// body must outlive the executor. The chain library is validated.
  ActionExecutor(body::RobotBody& body, ExecutorConfig config = {}, ChainLibrary chains = ChainLibrary::Builtin());

  /// Runs one action until it ends (completed, failed or interrupted by a reflex), ticking the
  /// observer as time passes. Unreachable targets, failed grasps and contacts are outcomes;
  /// only a malformed request (unknown action or parameter, missing point) throws
  /// macsi::Error, before anything moves.
  ActionOutcome Execute(const ActionRequest& request, TimeObserver& observer);
  ActionOutcome Execute(const ActionRequest& request);

  /// The arm chosen for a request (given, holding, or from the chain's arm_y).
  Arm ChooseArm(const ActionRequest& request) const;
  /// Whether a hand holds an object (from its last grasp judgement and the senses since).
  bool holding(Arm arm) const { return holding_[static_cast<int>(arm)]; }

  const ChainLibrary& chains() const { return chains_; }
  const ExecutorConfig& config() const { return config_; }
  Speaker& speaker() { return speaker_; }
  body::RobotBody& body() { return body_; }

 private:
  struct Run;
  enum class StepStatus { kDone, kFailed, kReflex };
  StepStatus RunChain(Run& run, const std::string& name, const StepSpec* include);
  StepStatus RunStep(Run& run, const StepSpec& step, const std::string& chain);
  bool FireReflex(Run& run, Reflex reflex, const std::string& step, const std::string& message);

  body::RobotBody& body_;
  ExecutorConfig config_;
  ChainLibrary chains_;
  Speaker speaker_;
  bool holding_[2] = {false, false};
};

}  // namespace macsi::action
