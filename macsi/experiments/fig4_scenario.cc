#include "macsi/experiments/fig4_scenario.h"

#include <algorithm>

#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/common/time_observer.h"

namespace macsi::experiments {

namespace {

using perception::EntityCategory;
using perception::SceneEntities;
using perception::SceneEntity;

// Renders and perceives the overhead camera at its rate while the behaviours make time pass:
// every tick of the observer (each control period of the robot or the caregiver, each chunk of
// an idle phase) checks the camera's fixed schedule.
class Camera {
 public:
  Camera(sim::World& world, const body::MujocoBody& body, const perception::ScenePerceptionConfig& config,
         const ScenarioSink& sink)
      : world_(world),
        body_(body),
        perception_(config),
        sink_(sink),
        period_s_(1.0 / world.camera_settings(sim::kOverheadCamera).fps),
        next_s_(world.time()) {}

  // A frame is due at every multiple of the period; ticks come at least every control period.
  void Tick() {
    const double t = world_.time();
    if (t + 1e-9 < next_s_) return;
    while (next_s_ <= t + 1e-9) next_s_ += period_s_;
    RgbdFrame frame = world_.Render(sim::kOverheadCamera);
    frame.index = frames_;
    const Proprioception p = body_.Sense();
    last_ = perception_.Process(frame, &p);
    if (sink_) sink_(ScenarioFrame{frame, p, last_, phase_, perception_});
    ++frames_;
  }
  TimeObserver Observer() {
    return TimeObserver(0, [this](double) { Tick(); });
  }
  // Lets the world run for s seconds of simulated time, watching.
  void Idle(double s, double chunk_s) {
    const double end = world_.time() + s;
    while (world_.time() + 1e-9 < end) {
      world_.StepFor(std::min(chunk_s, end - world_.time()));
      Tick();
    }
  }
  void Phase(const std::string& name, Fig4Outcome* out) {
    phase_ = name;
    out->phases.emplace_back(name, world_.time());
  }

  const SceneEntities& last() const { return last_; }
  int64_t frames() const { return frames_; }
  double time() const { return world_.time(); }

 private:
  sim::World& world_;
  const body::MujocoBody& body_;
  perception::ScenePerception perception_;
  const ScenarioSink& sink_;
  double period_s_, next_s_;
  int64_t frames_ = 0;
  SceneEntities last_;
  std::string phase_;
};

// The still object entity the robot acts on: visible, categorised as an object, still, with a
// 3-D centroid above the table in the reach box and away from the robot's own hands
// (proprioception); the largest if several.
const SceneEntity* ObjectToTake(const SceneEntities& scene, const Proprioception& p, const Fig4ScenarioConfig& config) {
  const SceneEntity* best = nullptr;
  for (const SceneEntity& e : scene.entities) {
    if (!e.visible || e.moving || e.category != EntityCategory::kObject || !e.centroid_robot) continue;
    const Vec3& c = *e.centroid_robot;
    if (c.z() < 0.005 || c.z() > config.reach_max_z || c.x() < config.reach_x_min || c.x() > config.reach_x_max ||
        std::abs(c.y()) > config.reach_y_max)
      continue;
    if ((c - p.hand(Arm::kLeft).pose.translation()).norm() < config.hand_exclusion_m ||
        (c - p.hand(Arm::kRight).pose.translation()).norm() < config.hand_exclusion_m)
      continue;
    if (!best || e.area_px > best->area_px) best = &e;
  }
  return best;
}

}  // namespace

nlohmann::json ToJson(const Fig4Outcome& o) {
  nlohmann::json phases = nlohmann::json::object();
  for (const auto& [name, t] : o.phases) phases[name] = t;
  nlohmann::json j = {{"object", o.object},   {"success", o.success},
                      {"message", o.message}, {"frames", o.frames},
                      {"phases", phases},     {"present", caregiver::ToJson(o.present)}};
  j["target_entity"] = o.target_entity ? nlohmann::json(*o.target_entity) : nlohmann::json();
  j["target"] = o.target ? nlohmann::json{o.target->x(), o.target->y(), o.target->z()} : nlohmann::json();
  j["take"] = o.take ? action::ToJson(*o.take) : nlohmann::json();
  j["lift"] = o.lift ? action::ToJson(*o.lift) : nlohmann::json();
  return j;
}

Fig4Outcome RunFig4Scenario(sim::World& world, const Fig4ScenarioConfig& config, const ScenarioSink& sink) {
  Fig4Outcome out;
  const std::vector<std::string> ids = world.object_ids();
  if (ids.empty()) Fail("fig4 scenario: the scene has no object");
  out.object = config.object.empty() ? ids.front() : config.object;
  if (std::find(ids.begin(), ids.end(), out.object) == ids.end())
    Fail("fig4 scenario: object '", out.object, "' is not in the scene");

  body::MujocoBody body(world, config.body);
  action::ActionExecutor robot(body, config.action);
  caregiver::Caregiver human(world, config.caregiver);
  Rng rng = Rng::Stream(config.seed, "fig4/caregiver");
  // the servos take hold of the arms before the camera starts
  world.StepFor(config.body_settle_s);
  Camera camera(world, body, config.perception, sink);
  TimeObserver observer = camera.Observer();
  const double chunk_s = config.action.control_period_s;

  // 1. the robot shows its hands
  camera.Phase("hand", &out);
  camera.Idle(config.idle_s, chunk_s);
  for (const Arm arm : {Arm::kRight, Arm::kLeft}) {
    for (const Vec3& p : config.hand_points) {
      action::ActionRequest reach;
      reach.type = "reach";
      reach.arm = arm;
      reach.target = arm == Arm::kRight ? p : Vec3(p.x(), -p.y(), p.z());
      reach.params["speed"] = config.reach_speed_m_s;
      robot.Execute(reach, observer);
      camera.Idle(config.pause_s, chunk_s);
    }
    action::ActionRequest home;
    home.type = "home";
    home.arm = arm;
    robot.Execute(home, observer);
    camera.Idle(config.idle_s, chunk_s);
  }

  // 2. the caregiver puts the object down
  camera.Phase("present", &out);
  robot.speaker().Say("Please, put the " + world.object_spec(out.object).name + " on the table", world.time());
  caregiver::PresentRequest put;
  if (!config.side.empty()) put.side = config.side;
  out.present = human.Present(out.object, observer, rng, put);
  if (!out.present.success) {
    out.message = "the caregiver did not put the object down: " + out.present.message;
    out.frames = camera.frames();
    return out;
  }

  // 3. the scene rests until perception has a still object to act on
  camera.Phase("rest", &out);
  const double rest_start = camera.time();
  const SceneEntity* target = nullptr;
  while (camera.time() - rest_start < config.max_rest_s) {
    camera.Idle(chunk_s, chunk_s);
    if (camera.time() - rest_start < config.rest_s) continue;
    target = ObjectToTake(camera.last(), body.Sense(), config);
    if (target) break;
  }
  if (!target) {
    out.message = "perception found no still object on the table";
    out.frames = camera.frames();
    return out;
  }
  out.target_entity = target->id;
  out.target = *target->centroid_robot;

  // 4. the robot takes and lifts it, acting on the perceived centroid
  camera.Phase("take", &out);
  action::ActionRequest take;
  take.type = "take";
  take.target = *out.target;
  take.label = world.object_spec(out.object).name;
  out.take = robot.Execute(take, observer);
  if (!out.take->success) {
    out.message = "take failed: " + out.take->message;
    camera.Idle(config.after_s, chunk_s);
    out.frames = camera.frames();
    return out;
  }
  camera.Phase("lift", &out);
  action::ActionRequest lift;
  lift.type = "lift";
  lift.target = *out.target;
  lift.params["height"] = config.lift_height_m;
  out.lift = robot.Execute(lift, observer);

  // 5. a moment with the object held
  camera.Phase("after", &out);
  camera.Idle(config.after_s, chunk_s);
  out.frames = camera.frames();
  out.success = out.lift->success;
  if (!out.success) out.message = "lift failed: " + out.lift->message;
  return out;
}

}  // namespace macsi::experiments
