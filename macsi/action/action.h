#pragma once
/// The action interface of the paper's §II-C: a request pi_k(x, theta) names an action type and
/// its parameters theta, among them a 3-D target in the robot frame (in the experiments, the
/// centroid of a perceived entity); the outcome reports what happened.
///
/// Actions are addressed by where things are, never by object name: `label` only feeds the
/// robot's speech ("Now I push the bear").

#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "macsi/common/geometry.h"
#include "macsi/common/proprioception.h"

namespace macsi::action {

struct ActionRequest {
  /// A chain of the executor's library: the elementary speak, look, reach, grasp, release,
  /// home, and the complex take, lift, rotate, push_left, push_right, put_on, throw, observe,
  /// give (see macsi/action/chain.h, `macsi act --list`).
  std::string type;
  /// Where to act, robot frame, metres.
  Vec3 target = Vec3::Zero();
  /// Which arm; by default chosen from the target's side (the chain's `arm_y`), or the arm
  /// that holds an object for actions that continue a grasp (lift, throw after take, ...).
  std::optional<Arm> arm;
  /// Overrides of the chain's numeric parameters (e.g. stroke, speed, drop_height); an unknown
  /// name is an error naming the chain's parameters.
  std::map<std::string, double> params;
  /// Further points of the robot frame some chains need (put_on: "place").
  std::map<std::string, Vec3> points;
  /// The object's name, only for speech.
  std::string label;
  /// The text of a speak action.
  std::string text;
};

/// The reflexes: pre-coded reactions interrupting an action on unpredictable events.
enum class Reflex {
  kNone = 0,
  kContact,      ///< external force at the hand above the threshold (e.g. the table hit)
  kObjectLost,   ///< the grasped object slipped out of the hand while it was carried
  kOutOfReach,   ///< the target (or the path to it) is beyond the arm's reach
  kGraspFailed,  ///< the fingers closed without holding anything
};
const char* ReflexName(Reflex r);

/// What the hand sensed when a grasp was judged (robot's own senses only).
struct GraspResult {
  bool attempted = false;
  bool holding = false;        ///< both pads touch and the fingers stopped on something
  double aperture = 0;         ///< 0 closed .. 1 open, when judged
  double touch_left_n = 0;     ///< pad normal forces, N
  double touch_right_n = 0;
  double time_s = 0;           ///< since the action's start
};

/// What the push step measured (robot's own senses).
struct PushResult {
  bool attempted = false;
  bool contact = false;                 ///< the hand felt the object
  double contact_time_s = 0;            ///< since the action's start
  double travel_before_contact_m = 0;   ///< hand travel along the push direction
  double travel_after_contact_m = 0;
  double speed_m_s = 0;                 ///< commanded speed of the stroke
};

/// One executed step, for the log.
struct StepRecord {
  std::string name;     ///< chain[index]/step, e.g. "pick[2]/reach"
  double start_s = 0;   ///< since the action's start
  double end_s = 0;
  std::string status;   ///< "done", "failed: ...", or the reflex name
};

struct ActionOutcome {
  std::string type;
  Arm arm = Arm::kRight;
  /// Every step completed and none failed (a push felt its object, a grasp held).
  bool success = false;
  /// The reflex that interrupted the action, if any, when (since the start) and in which step.
  Reflex reflex = Reflex::kNone;
  double reflex_time_s = 0;
  std::string reflex_step;
  std::string message;        ///< human-readable reason of a failure
  double start_time_s = 0;    ///< body clock
  double duration_s = 0;      ///< simulated (body) time the action took
  Proprioception start, end;  ///< proprioception before and after
  GraspResult grasp;
  PushResult push;
  bool holding_at_end = false;  ///< the hand holds an object when the action ends
  double max_wrist_force_n = 0;  ///< largest external force felt at the acting hand
  std::vector<std::string> speech;
  std::vector<StepRecord> steps;
};

nlohmann::json ToJson(const ActionOutcome& outcome);
nlohmann::json ToJson(const ActionRequest& request);
nlohmann::json ToJson(const Proprioception& p);

}  // namespace macsi::action
