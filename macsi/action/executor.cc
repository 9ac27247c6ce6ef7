#include "macsi/action/executor.h"

#include <cmath>
#include <functional>
#include <set>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::action {

void ExecutorConfig::Read(YamlReader& r) {
  r.Read("control_period_s", &control_period_s);
  r.Read("contact_force_n", &contact_force_n);
  r.Read("push_contact_force_n", &push_contact_force_n);
  r.Read("tracking_tolerance_m", &tracking_tolerance_m);
  r.Read("tracking_confirm_s", &tracking_confirm_s);
  r.Read("best_effort_m", &best_effort_m);
  r.Read("reach_speed_m_s", &reach_speed_m_s);
  r.Read("min_motion_s", &min_motion_s);
  r.Read("joint_speed_rad_s", &joint_speed_rad_s);
  r.Read("settle_s", &settle_s);
  r.Read("top_down_tilts_rad", &top_down_tilts_rad);
  r.Read("hold_min_touch_n", &hold_min_touch_n);
  r.Read("hold_min_aperture", &hold_min_aperture);
  r.Read("grasp_close_s", &grasp_close_s);
  r.Read("grasp_settle_s", &grasp_settle_s);
  r.Read("lost_confirm_s", &lost_confirm_s);
  r.Read("home_duration_s", &home_duration_s);
  r.Read("until_contact_force_n", &until_contact_force_n);
  r.Read("step_timeout_margin_s", &step_timeout_margin_s);
  r.Section("speech", [&](YamlReader& s) { speech.Read(s); });
  r.Finish();
  if (control_period_s <= 0 || contact_force_n <= 0 || tracking_tolerance_m <= 0 || reach_speed_m_s <= 0 ||
      min_motion_s <= 0 || home_duration_s <= 0 || step_timeout_margin_s <= 0)
    Fail(r.context(), ": periods, forces, speeds and durations must be positive");
}

namespace {

constexpr int kTorsoAndNeck[4] = {0, 1, 2, 3};
constexpr double kMaxTurnRate = 1.0;  // rad/s, mean hand rotation rate of reaches without a duration

Vec3 HandPosition(const Proprioception& p, Arm arm) { return p.hand(arm).pose.translation(); }

double MinTouch(const HandState& h) { return std::min(h.finger_touch_left, h.finger_touch_right); }

// Fingers as close to straight down as possible with the open side of the grip (hand z, or
// -z) facing the point `toward`; roll turns the hand about that line of sight.
Mat3 TowardOrientation(const Vec3& at, const Vec3& toward, double roll, bool flip) {
  Vec3 v = toward - at;
  if (v.norm() < 1e-6) v = Vec3::UnitZ();
  v.normalize();
  const Vec3 z = flip ? v : Vec3(-v);
  Vec3 x = Vec3(0, 0, -1) - Vec3(0, 0, -1).dot(z) * z;
  if (x.norm() < 1e-6) x = Vec3::UnitX() - Vec3::UnitX().dot(z) * z;
  x.normalize();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return Eigen::AngleAxisd(roll, z).toRotationMatrix() * R;
}

// TopDownHandOrientation(yaw) turned about its closing axis so that the fingers lean by tilt
// towards the back of the hand (hand z).
Mat3 TiltedTopDown(double yaw, double tilt) {
  return body::TopDownHandOrientation(yaw).toRotationMatrix() * Eigen::AngleAxisd(-tilt, Vec3::UnitY()).toRotationMatrix();
}

double AngleBetween(const Mat3& a, const Mat3& b) { return Eigen::AngleAxisd(a * b.transpose()).angle(); }

std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
  return s;
}

}  // namespace

const char* ReflexName(Reflex r) {
  switch (r) {
    case Reflex::kNone: return "none";
    case Reflex::kContact: return "contact";
    case Reflex::kObjectLost: return "object_lost";
    case Reflex::kOutOfReach: return "out_of_reach";
    case Reflex::kGraspFailed: return "grasp_failed";
  }
  return "?";
}

struct ActionExecutor::Run {
  const ActionRequest& request;
  TimeObserver& observer;
  ActionOutcome& outcome;
  Arm arm;
  Scope scope;
  double t0 = 0;
  bool reflexes_enabled = true;
  bool failed = false;
  std::optional<double> last_tilt;  // of the last top-down reach
  Vec3 force_baseline = Vec3::Zero();
  Proprioception now;
};

ActionExecutor::ActionExecutor(body::RobotBody& body, ExecutorConfig config, ChainLibrary chains)
    : body_(body), config_(std::move(config)), chains_(std::move(chains)), speaker_(config_.speech) {
  chains_.Validate();
  for (const char* reflex : {"reflex_contact", "reflex_object_lost", "reflex_out_of_reach", "reflex_grasp_failed"})
    chains_.Get(reflex);
}

ActionOutcome ActionExecutor::Execute(const ActionRequest& request) {
  TimeObserver none;
  return Execute(request, none);
}

Arm ActionExecutor::ChooseArm(const ActionRequest& request) const {
  if (request.arm) return *request.arm;
  const ChainSpec& chain = chains_.Get(request.type);
  if (holding_[0] != holding_[1]) return holding_[0] ? Arm::kLeft : Arm::kRight;
  double y = request.target.y();
  if (!chain.arm_y.empty()) {
    Scope scope;
    scope["target"] = Value::Vector(request.target);
    scope["pi"] = Value::Number(M_PI);
    for (const auto& [name, p] : request.points) scope[name] = Value::Vector(p);
    for (const auto& [name, e] : chains_.AllParams(request.type)) {
      const auto it = request.params.find(name);
      scope[name] = it != request.params.end() ? Value::Number(it->second) : e.Evaluate(scope);
    }
    y = chain.arm_y.EvaluateNumber(scope);
  }
  return y >= 0 ? Arm::kLeft : Arm::kRight;
}

ActionOutcome ActionExecutor::Execute(const ActionRequest& request, TimeObserver& observer) {
  ActionOutcome out;
  out.type = request.type;
  const ChainSpec& chain = chains_.Get(request.type);
  const auto params = chains_.AllParams(request.type);
  for (const auto& [name, v] : request.params) {
    bool known = false;
    for (const auto& [p, e] : params) known |= p == name;
    if (!known) {
      std::string list;
      for (const auto& [p, e] : params) list += (list.empty() ? "" : ", ") + p;
      Fail("action '", request.type, "' has no parameter '", name, "' (parameters: ", list.empty() ? "none" : list, ")");
    }
    if (!std::isfinite(v)) Fail("action '", request.type, "': parameter '", name, "' is not finite");
  }
  if (!request.target.allFinite()) Fail("action '", request.type, "': the target is not finite");
  const Arm arm = ChooseArm(request);
  out.arm = arm;

  Run run{request, observer, out, arm, {}};
  run.t0 = body_.time();
  run.now = body_.Sense();
  out.start = run.now;
  out.start_time_s = run.t0;
  Scope& scope = run.scope;
  scope["target"] = Value::Vector(request.target);
  scope["pi"] = Value::Number(M_PI);
  scope["side"] = Value::Number(arm == Arm::kLeft ? 1.0 : -1.0);
  scope["start_hand"] = Value::Vector(HandPosition(run.now, arm));
  scope["hand"] = scope["start_hand"];
  scope["head"] = Value::Vector(body_.HeadCameraPose().translation());
  for (const auto& [name, p] : request.points) scope[name] = Value::Vector(p);
  for (const auto& [name, e] : params) {
    const auto it = request.params.find(name);
    scope[name] = it != request.params.end() ? Value::Number(it->second) : e.Evaluate(scope);
  }

  // every variable the chain will read must be defined by then: fail before moving
  std::set<std::string> defined;
  for (const auto& [k, v] : scope) defined.insert(k);
  std::set<std::string> used;
  std::set<std::string> visited;
  std::function<void(const std::string&)> collect = [&](const std::string& name) {
    if (!visited.insert(name).second) return;
    const ChainSpec& c = chains_.Get(name);
    for (const auto& [k, e] : c.let) {
      defined.insert(k);
      for (const auto& v : e.Variables()) used.insert(v);
    }
    for (const StepSpec& s : c.steps) {
      for (const auto& [k, e] : s.args)
        for (const auto& v : e.Variables()) used.insert(v);
      if (!s.chain.empty()) collect(s.chain);
    }
  };
  collect(request.type);
  for (const std::string& v : used)
    if (!defined.count(v))
      Fail("action '", request.type, "' needs '", v, "', which neither the request (target, points, params) nor the chain defines");

  spdlog::debug("action {} with the {} arm at ({:.3f}, {:.3f}, {:.3f})", request.type, ArmName(arm),
                request.target.x(), request.target.y(), request.target.z());
  const StepStatus status = RunChain(run, chain.name, nullptr);
  out.end = body_.Sense();
  out.duration_s = body_.time() - run.t0;
  out.holding_at_end = holding_[static_cast<int>(arm)];
  out.success = status == StepStatus::kDone && !run.failed && out.reflex == Reflex::kNone;
  return out;
}

ActionExecutor::StepStatus ActionExecutor::RunChain(Run& run, const std::string& name, const StepSpec* include) {
  const ChainSpec& c = chains_.Get(name);
  Scope& scope = run.scope;
  // `with:` overrides hold for the included chain only
  std::vector<std::pair<std::string, std::optional<Value>>> saved;
  if (include) {
    for (const auto& [k, e] : include->args) {
      const auto it = scope.find(k);
      saved.emplace_back(k, it == scope.end() ? std::nullopt : std::optional<Value>(it->second));
      scope[k] = e.Evaluate(scope);
    }
  }
  scope["hand"] = Value::Vector(HandPosition(body_.Sense(), run.arm));
  for (const auto& [k, e] : c.let) scope[k] = e.Evaluate(scope);
  StepStatus result = StepStatus::kDone;
  for (size_t i = 0; i < c.steps.size(); ++i) {
    const StepSpec& step = c.steps[i];
    const StepStatus s = step.chain.empty() ? RunStep(run, step, name + "[" + std::to_string(i) + "]")
                                            : RunChain(run, step.chain, &step);
    if (s == StepStatus::kReflex) {
      result = s;
      break;
    }
    if (s == StepStatus::kFailed) result = s;
  }
  for (const auto& [k, v] : saved) {
    if (v) scope[k] = *v;
    else scope.erase(k);
  }
  return result;
}

bool ActionExecutor::FireReflex(Run& run, Reflex reflex, const std::string& step, const std::string& message) {
  if (!run.reflexes_enabled) return false;
  ActionOutcome& out = run.outcome;
  out.reflex = reflex;
  out.reflex_time_s = body_.time() - run.t0;
  out.reflex_step = step;
  out.message = message;
  spdlog::debug("reflex {} in {} at {:.2f} s: {}", ReflexName(reflex), step, out.reflex_time_s, message);
  run.reflexes_enabled = false;
  RunChain(run, std::string("reflex_") + ReflexName(reflex), nullptr);
  return true;
}

ActionExecutor::StepStatus ActionExecutor::RunStep(Run& run, const StepSpec& step, const std::string& chain) {
  ActionOutcome& out = run.outcome;
  Scope& scope = run.scope;
  const int a = static_cast<int>(run.arm);
  run.now = body_.Sense();
  scope["hand"] = Value::Vector(HandPosition(run.now, run.arm));
  run.force_baseline = run.now.hand(run.arm).wrist_force;
  const std::string name = chain + "/" + step.kind;
  StepRecord record;
  record.name = name;
  record.start_s = body_.time() - run.t0;

  auto has = [&](const char* k) { return step.args.count(k) > 0; };
  auto number = [&](const char* k, double fallback) {
    const auto it = step.args.find(k);
    return it == step.args.end() ? fallback : it->second.EvaluateNumber(scope);
  };
  auto vector = [&](const char* k) {
    const auto it = step.args.find(k);
    MACSI_CHECK(it != step.args.end(), step.context, ": step needs '", k, "'");
    return it->second.EvaluateVector(scope);
  };
  auto word = [&](const char* k, const std::string& fallback) {
    const auto it = step.words.find(k);
    return it == step.words.end() ? fallback : it->second;
  };
  const bool guarded = word("guard", "all") != "none";

  // Runs the control loop until done() or the time limit, with the reflexes watching.
  double lost_since = -1, tracking_since = -1;
  const bool pushing = step.kind == "push";
  Vec3 motion_dir = Vec3::Zero();  // planned direction of the hand, robot frame
  auto loop = [&](double limit_s, bool contact_guard, bool until_contact,
                  const std::function<bool()>& done) -> StepStatus {
    const double end = body_.time() + limit_s;
    while (body_.time() + 1e-9 < end) {
      if (done && done()) return StepStatus::kDone;
      body_.Advance(config_.control_period_s);
      run.observer.Tick(body_.time());
      run.now = body_.Sense();
      const double t = body_.time();
      const HandState& h = run.now.hand(run.arm);
      // contact: the environment resisting the hand's motion (the external force against the
      // planned direction of a Cartesian motion, else against the measured velocity; a carried
      // object's weight resists a lift a little); a push expects its object's resistance, so
      // there only the table (upwards) or a much larger force is harmful; any step stops on a
      // large change of the external force
      const Vec3 dF = h.wrist_force - run.force_baseline;
      const double change = dF.norm();
      out.max_wrist_force_n = std::max(out.max_wrist_force_n, h.wrist_force.norm());
      Vec3 u = motion_dir;
      if (u.isZero() && h.linear_velocity.norm() > 0.02) u = h.linear_velocity.normalized();
      const double resistance = -h.wrist_force.dot(u);
      if (until_contact && resistance > config_.until_contact_force_n) {
        body_.Stop(run.arm);
        return StepStatus::kDone;
      }
      const bool harmful = pushing ? resistance > config_.push_contact_force_n || dF.z() > config_.contact_force_n
                                   : resistance > config_.contact_force_n;
      if (guarded && contact_guard && (harmful || change > config_.push_contact_force_n) &&
          FireReflex(run, Reflex::kContact, name,
                     "external force at the hand changed by " + std::to_string(change) + " N (" +
                         std::to_string(resistance) + " N against the motion)"))
        return StepStatus::kReflex;
      if (guarded && holding_[a]) {
        const bool lost = MinTouch(h) < config_.hold_min_touch_n || h.finger_aperture < config_.hold_min_aperture;
        if (!lost) lost_since = -1;
        else if (lost_since < 0) lost_since = t;
        if (lost_since >= 0 && t - lost_since >= config_.lost_confirm_s) {
          holding_[a] = false;
          if (FireReflex(run, Reflex::kObjectLost, name, "the pads lost touch while carrying")) return StepStatus::kReflex;
        }
      }
      if (guarded) {
        const bool far = body_.HandTrackingError(run.arm) > config_.tracking_tolerance_m;
        if (!far) tracking_since = -1;
        else if (tracking_since < 0) tracking_since = t;
        if (tracking_since >= 0 && t - tracking_since >= config_.tracking_confirm_s &&
            FireReflex(run, Reflex::kOutOfReach, name, "the hand cannot follow its path"))
          return StepStatus::kReflex;
      }
    }
    return StepStatus::kDone;
  };
  auto finish = [&](StepStatus s, const std::string& status) {
    record.end_s = body_.time() - run.t0;
    record.status = s == StepStatus::kReflex ? std::string("reflex: ") + ReflexName(out.reflex) : status;
    out.steps.push_back(record);
    if (s == StepStatus::kFailed) {
      run.failed = true;
      if (out.message.empty()) out.message = name + ": " + status;
    }
    return s;
  };
  auto settle_after_motion = [&](double planned_s, bool contact_guard, bool until_contact) {
    StepStatus s = loop(planned_s + config_.step_timeout_margin_s, contact_guard, until_contact,
                        [&] { return !body_.IsMoving(run.arm); });
    if (s != StepStatus::kDone) return s;
    // after a stop on contact the contact persists: settle without the contact guard
    return loop(config_.settle_s, contact_guard && !until_contact, false, nullptr);
  };

  const std::string& kind = step.kind;
  if (kind == "speak") {
    std::string label = run.request.label.empty() ? "object" : run.request.label;
    std::string text = ReplaceAll(ReplaceAll(word("text", ""), "{label}", label), "{text}", run.request.text);
    speaker_.Say(text, body_.time());
    out.speech.push_back(text);
    const double duration = speaker_.config().seconds_per_character * static_cast<double>(text.size());
    return finish(duration > 0 ? loop(duration, false, false, nullptr) : StepStatus::kDone, "done");
  }
  if (kind == "look") {
    const double duration = number("duration", 0.4);
    body_.LookAt(vector("at"), duration);
    return finish(word("wait", "no") == "yes" ? loop(duration, false, false, nullptr) : StepStatus::kDone, "done");
  }
  if (kind == "open") {
    const double duration = number("duration", 0.3);
    body_.SetAperture(run.arm, number("aperture", 1.0), duration);
    return finish(loop(duration, false, false, nullptr), "done");
  }
  if (kind == "release") {
    const double duration = number("duration", 0.25);
    body_.SetAperture(run.arm, 1.0, duration);
    holding_[a] = false;
    return finish(loop(duration, false, false, nullptr), "done");
  }
  if (kind == "wait") return finish(loop(number("duration", 0.5), guarded, false, nullptr), "done");
  if (kind == "stop") {
    body_.Stop(run.arm);
    return finish(StepStatus::kDone, "done");
  }
  if (kind == "grasp") {
    const double duration = number("duration", config_.grasp_close_s);
    body_.SetAperture(run.arm, 0.0, duration);
    holding_[a] = false;
    const StepStatus s = loop(duration + number("settle", config_.grasp_settle_s), false, false, nullptr);
    if (s != StepStatus::kDone) return finish(s, "");
    const HandState& h = run.now.hand(run.arm);
    GraspResult& g = out.grasp;
    g.attempted = true;
    g.aperture = h.finger_aperture;
    g.touch_left_n = h.finger_touch_left;
    g.touch_right_n = h.finger_touch_right;
    g.time_s = body_.time() - run.t0;
    g.holding = MinTouch(h) >= config_.hold_min_touch_n && h.finger_aperture >= config_.hold_min_aperture;
    if (!g.holding) {
      const std::string why = "the fingers closed on nothing (aperture " + std::to_string(h.finger_aperture) +
                              ", touch " + std::to_string(h.finger_touch_left) + " / " +
                              std::to_string(h.finger_touch_right) + " N)";
      if (FireReflex(run, Reflex::kGraspFailed, name, why)) return finish(StepStatus::kReflex, "");
      return finish(StepStatus::kFailed, "failed: grasp");
    }
    holding_[a] = true;
    return finish(StepStatus::kDone, "done");
  }
  if (kind == "home") {
    const double duration = number("duration", config_.home_duration_s);
    // the elbow and wrist fold first (the hand rises towards the shoulder), the shoulder and
    // torso follow over the whole duration: the hand does not sweep low over the table
    const std::vector<int> arm = body_.ArmJoints(run.arm);
    const std::vector<double> home = body_.HomePosture();
    std::vector<int> first(arm.begin() + 3, arm.end()), rest(arm.begin(), arm.begin() + 3);
    rest.insert(rest.end(), std::begin(kTorsoAndNeck), std::end(kTorsoAndNeck));
    std::vector<double> q_first, q_rest;
    for (int j : first) q_first.push_back(home[j]);
    for (int j : rest) q_rest.push_back(home[j]);
    body_.MoveJoints(first, q_first, 0.6 * duration);
    body_.MoveJoints(rest, q_rest, duration);
    // an empty hand opens back to its rest aperture
    if (!holding_[a]) {
      const int finger = body_.JointIndex(run.arm == Arm::kLeft ? "l_finger_a" : "r_finger_a");
      body_.SetAperture(run.arm, home[finger] / body_.joints()[finger].upper, duration);
    }
    return finish(settle_after_motion(duration, true, false), "done");
  }
  if (kind == "reach") {
    Vec3 at = vector("at");
    const std::string orientation = word("orientation", "top_down");
    const Mat3 R_now = run.now.hand(run.arm).pose.linear();
    Pose target = Pose::Identity();
    target.translation() = at;
    body::HandConstraint constraint = body::HandConstraint::kPose;
    body::ReachCheck check;
    bool checked = false;
    if (orientation == "top_down") {
      // fingers down, or tilted about the closing axis towards the back of the hand when the arm
      // cannot point them straight down there: the first reachable tilt wins, the tilt of the
      // previous reach first (a descent keeps its approach's orientation)
      const double yaw = has("yaw") ? number("yaw", 0) : scope.count("yaw") ? scope.at("yaw").number : 0.0;
      std::vector<double> tilts;
      if (has("tilt")) {
        tilts = {number("tilt", 0)};
      } else {
        if (run.last_tilt) tilts.push_back(*run.last_tilt);
        for (double t : config_.top_down_tilts_rad) tilts.push_back(t);
      }
      double best = 1e9;
      bool found = false;
      for (double tilt : tilts) {
        // the two-pad hand is symmetric: of yaw and yaw + pi, the one nearer the hand's
        // present orientation first
        const Mat3 R0 = TiltedTopDown(yaw, tilt), R1 = TiltedTopDown(yaw + M_PI, tilt);
        const bool near1 = AngleBetween(R1, R_now) < AngleBetween(R0, R_now);
        for (int k = 0; k < 2 && !found; ++k) {
          Pose candidate = target;
          candidate.linear() = (k == 0) != near1 ? R0 : R1;
          const body::ReachCheck c = body_.CheckReach(run.arm, candidate, body::HandConstraint::kPose);
          const double score = c.position_error_m + 0.1 * c.orientation_error_rad;
          if (c.reachable || score < best) {
            best = score;
            target = candidate;
            check = c;
            run.last_tilt = tilt;
          }
          found = c.reachable;
        }
        if (found) break;
      }
      checked = true;
    } else if (orientation == "keep") {
      target.linear() = R_now;
    } else {
      // either open side of the grip may face the point: take the one the arm reaches best
      const Vec3 toward = vector("toward");
      const double roll = number("roll", 0);
      double best = 1e9;
      for (bool flip : {false, true}) {
        Pose candidate = target;
        candidate.linear() = TowardOrientation(at, toward, roll, flip);
        const body::ReachCheck c = body_.CheckReach(run.arm, candidate, constraint);
        const double score = c.position_error_m + 0.1 * c.orientation_error_rad;
        if (score < best) {
          best = score;
          target = candidate;
          check = c;
        }
      }
      checked = true;
    }
    const std::string cons = word("constraint", "");
    if (cons == "pose") constraint = body::HandConstraint::kPose;
    if (cons == "closing_axis") constraint = body::HandConstraint::kClosingAxis;
    if (!checked || !cons.empty()) check = body_.CheckReach(run.arm, target, constraint);
    if (!check.reachable && word("best_effort", "no") == "yes" &&
        check.position_error_m <= config_.best_effort_m) {
      // as far as the arm goes (e.g. a lift near the body): the closest reachable pose
      target = check.closest;
      check.reachable = true;
      at = target.translation();
    }
    if (!check.reachable) {
      const std::string why = "target (" + std::to_string(at.x()) + ", " + std::to_string(at.y()) + ", " +
                              std::to_string(at.z()) + ") out of reach of the " + ArmName(run.arm) + " arm by " +
                              std::to_string(check.position_error_m) + " m, " +
                              std::to_string(check.orientation_error_rad) + " rad";
      if (FireReflex(run, Reflex::kOutOfReach, name, why)) return finish(StepStatus::kReflex, "");
      return finish(StepStatus::kFailed, "failed: out of reach");
    }
    const Vec3 from = run.now.hand(run.arm).pose.translation();
    double duration = 0;
    if (has("duration")) {
      duration = std::max(number("duration", 0), config_.control_period_s);
    } else {
      const double speed = std::max(number("speed", config_.reach_speed_m_s), 1e-3);
      duration = std::max({config_.min_motion_s, (at - from).norm() / speed,
                           AngleBetween(check.closest.linear(), R_now) / kMaxTurnRate});
    }
    if ((at - from).norm() > 1e-3 && word("path", "line") == "line") motion_dir = (at - from).normalized();
    if (word("path", "line") == "joint") {
      // a transport motion: straight in joint space to the posture the reach check found
      std::vector<int> joints = body_.ArmJoints(run.arm);
      joints.push_back(0);
      joints.push_back(1);
      std::vector<double> q;
      double largest = 0;
      for (int j : joints) {
        q.push_back(check.q[j]);
        largest = std::max(largest, std::fabs(check.q[j] - run.now.q[j]));
      }
      if (!has("duration")) duration = std::max(duration, largest / config_.joint_speed_rad_s);
      body_.MoveJoints(joints, q, duration);
    } else {
      body_.MoveHand(run.arm, target, duration, constraint);
    }
    const bool until = word("until", "") == "contact";
    return finish(settle_after_motion(duration, true, until), "done");
  }
  if (kind == "push") {
    Vec3 dir = vector("direction");
    dir.z() = 0;
    if (dir.norm() < 1e-9) Fail(step.context, ": push direction must be horizontal and non-zero");
    dir.normalize();
    const double speed = std::max(number("speed", 0.25), 1e-3);
    const double after = number("after_contact", 0.08);
    const double max_travel = number("max_travel", 0.25);
    const double contact_force = number("contact_force", 0.4);
    const double ramp = std::max(number("ramp", 0.08), 0.0);
    PushResult& p = out.push;
    p = PushResult{};
    p.attempted = true;
    p.speed_m_s = speed;
    const Vec3 p0 = run.now.hand(run.arm).pose.translation();
    Vec3 contact_at = p0;
    bool braking = false;
    motion_dir = dir;
    body_.MoveHandVelocity(run.arm, speed * dir, ramp, body::HandConstraint::kPose);
    // the stroke: constant speed until `after` beyond first contact (braking included), then
    // to rest; no contact within max_travel ends it too
    const StepStatus s = loop((max_travel + after) / speed + 2 * ramp + config_.step_timeout_margin_s, true, false, [&] {
      const HandState& h = run.now.hand(run.arm);
      const Vec3 pos = h.pose.translation();
      if (!p.contact && !braking) {
        const double resistance = -(h.wrist_force - run.force_baseline).dot(dir);
        if (resistance > contact_force) {
          p.contact = true;
          contact_at = pos;
          p.contact_time_s = body_.time() - run.t0;
          p.travel_before_contact_m = (pos - p0).dot(dir);
        } else if ((pos - p0).dot(dir) >= max_travel) {
          body_.MoveHandVelocity(run.arm, Vec3::Zero(), ramp);
          braking = true;
        }
      }
      // brake so that the hand comes to rest `after` beyond where it felt the contact: the
      // commanded reference (ahead of the hand) stops after the braking ramp's v * ramp / 2
      const Vec3 reference = body_.HandReference(run.arm).translation();
      if (p.contact && !braking && (reference - contact_at).dot(dir) >= after - 0.5 * speed * ramp) {
        body_.MoveHandVelocity(run.arm, Vec3::Zero(), ramp);
        braking = true;
      }
      if (p.contact) p.travel_after_contact_m = (pos - contact_at).dot(dir);
      return braking && !body_.IsMoving(run.arm);
    });
    if (s != StepStatus::kDone) return finish(s, "");
    const StepStatus settled = loop(config_.settle_s, true, false, nullptr);
    if (settled != StepStatus::kDone) return finish(settled, "");
    return finish(p.contact ? StepStatus::kDone : StepStatus::kFailed,
                  p.contact ? "done" : "failed: no contact within max_travel");
  }
  MACSI_CHECK(false, "unknown step kind ", kind);
}

}  // namespace macsi::action
