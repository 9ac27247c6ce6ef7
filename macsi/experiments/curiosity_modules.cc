#include "macsi/experiments/curiosity_modules.h"

#include "macsi/action/executor.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/caregiver/caregiver.h"
#include "macsi/common/error.h"
#include "macsi/common/random.h"
#include "macsi/common/time_observer.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

CuriosityExperimentConfig ResolveCuriosityConfig(const CuriosityExperimentConfig& config_in) {
  CuriosityExperimentConfig config = config_in;
  config.curiosity.selection =
      config.strategy == "random" ? curiosity::SelectionRule::kRandom : curiosity::SelectionRule::kSgimActs;
  config.caregiver.teacher = caregiver::ParseTeacherProfile(config.teacher);
  config.Validate();
  return config;
}

// ---- robot interface ----------------------------------------------------------------------------

struct LocalRobot::Impl {
  explicit Impl(const CuriosityExperimentConfig& c) : config(c), caregiver_rng(Rng::Stream(c.seed, "caregiver")) {
    const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
    // the world: every object starts on the caregiver's shelf
    sim::SceneSpec scene;
    scene.seed = config.seed;
    for (const auto& id : config.objects) scene.objects.push_back({id, std::nullopt, 0.0, ""});
    world = sim::World::Create(scene, catalogue);
  }
  void NeedStep(const char* what) const {
    if (!robot) Fail("robot interface: ", what, " outside a step (BeginStep first)");
  }

  CuriosityExperimentConfig config;
  std::unique_ptr<sim::World> world;
  Rng caregiver_rng;
  std::string caregiver_state;
  // the modules acting in the world, attached for one step
  std::unique_ptr<body::MujocoBody> body;
  std::unique_ptr<action::ActionExecutor> robot;
  std::unique_ptr<caregiver::Caregiver> human;
  TimeObserver observer;  // perception runs at the still moments (pre and post)
};

LocalRobot::LocalRobot(const CuriosityExperimentConfig& config) : impl_(std::make_unique<Impl>(config)) {}
LocalRobot::~LocalRobot() = default;

std::vector<Vec3> LocalRobot::HomeHands() {
  body::MujocoBody body(*impl_->world, impl_->config.body);
  const Proprioception p = body.Sense();
  return {p.hand(Arm::kLeft).pose.translation(), p.hand(Arm::kRight).pose.translation()};
}

std::string LocalRobot::ObjectName(const std::string& label) { return impl_->world->object_spec(label).name; }

void LocalRobot::BeginStep(int) {
  Impl& s = *impl_;
  // attached afresh at every step boundary, so that a resumed run continues exactly as an
  // uninterrupted one
  s.robot.reset();
  s.human.reset();
  s.body = std::make_unique<body::MujocoBody>(*s.world, s.config.body);
  s.robot = std::make_unique<action::ActionExecutor>(*s.body, s.config.action);
  s.human = std::make_unique<caregiver::Caregiver>(*s.world, s.config.caregiver);
  if (!s.caregiver_state.empty()) s.human->RestoreState(s.caregiver_state);
  s.observer = TimeObserver();
}

StillLook LocalRobot::Look() {
  Impl& s = *impl_;
  s.NeedStep("look");
  StillLook look;
  look.frame = s.world->Render(sim::kOverheadCamera);
  look.proprioception = s.body->Sense();
  return look;
}

void LocalRobot::Say(const std::string& text) {
  impl_->NeedStep("say");
  impl_->robot->speaker().Say(text, impl_->world->time());
}

nlohmann::json LocalRobot::Present(const std::string& label) {
  impl_->NeedStep("present");
  return caregiver::ToJson(impl_->human->Present(label, impl_->observer, impl_->caregiver_rng));
}

nlohmann::json LocalRobot::Show(const std::string& label) {
  impl_->NeedStep("show");
  return caregiver::ToJson(impl_->human->Show(label, impl_->observer, impl_->caregiver_rng));
}

nlohmann::json LocalRobot::Manipulate(const std::string& label) {
  impl_->NeedStep("manipulate");
  return caregiver::ToJson(impl_->human->Manipulate(label, impl_->observer, impl_->caregiver_rng));
}

nlohmann::json LocalRobot::Execute(const action::ActionRequest& request) {
  impl_->NeedStep("execute");
  return action::ToJson(impl_->robot->Execute(request, impl_->observer));
}

void LocalRobot::Settle(double s) { impl_->world->StepFor(s); }

double LocalRobot::Time() { return impl_->world->time(); }

RobotState LocalRobot::EndStep() {
  Impl& s = *impl_;
  s.NeedStep("end step");
  s.caregiver_state = s.human->SaveState();
  RobotState out;
  out.caregiver = s.caregiver_state;
  out.caregiver_rng = s.caregiver_rng.State();
  // the modules leave the world before it is saved (their controllers are re-attached at the
  // next step)
  out.world = s.world->SaveState();
  // continue from the snapshot itself: restoring recomputes the derived quantities (positions
  // of bodies, contacts) that MuJoCo otherwise leaves one physics step stale, exactly as a
  // resumed run sees them
  s.world->RestoreState(out.world);
  s.human.reset();
  s.robot.reset();
  s.body.reset();
  return out;
}

void LocalRobot::Restore(const RobotState& state) {
  Impl& s = *impl_;
  s.world->RestoreState(state.world);
  s.caregiver_state = state.caregiver;
  if (!state.caregiver_rng.empty()) s.caregiver_rng.SetState(state.caregiver_rng);
}

// ---- perception ---------------------------------------------------------------------------------

LocalPerception::LocalPerception(const CuriosityExperimentConfig& config)
    : still_(config.still), model_(config.appearance) {}

StillScene LocalPerception::Observe(const StillLook& look) {
  last_frame_ = look.frame;
  last_scene_ = ObserveStillScene(look.frame, &look.proprioception, {}, still_);
  return last_scene_;
}

const ObjectCandidate& LocalPerception::Object(size_t object) const {
  if (object >= last_scene_.objects.size())
    Fail("perception: no object ", object, " in the last scene (", last_scene_.objects.size(), " objects)");
  return last_scene_.objects[object];
}

appearance::Recognition LocalPerception::Recognize(size_t object) {
  return model_.Recognize(AppearanceInputOf(last_frame_, Object(object)));
}

appearance::LearnOutcome LocalPerception::Learn(size_t object, const std::string& label) {
  return model_.Learn(AppearanceInputOf(last_frame_, Object(object)), label);
}

std::string LocalPerception::SaveModel() { return model_.Serialize(); }

void LocalPerception::RestoreModel(const std::string& bytes) {
  model_ = appearance::AppearanceModel::Deserialize(bytes, "saved appearance model");
}

nlohmann::json LocalPerception::Evaluate(const ModelEvaluator& evaluator) { return evaluator(model_); }

// ---- curiosity ----------------------------------------------------------------------------------

LocalCuriosity::LocalCuriosity(const CuriosityExperimentConfig& config)
    : learner_(config.curiosity, config.objects, Rng::Stream(config.seed, "curiosity")) {}

Decision LocalCuriosity::Choose() {
  Decision d;
  d.choice = learner_.Choose();
  d.task = learner_.task_name(d.choice.task);
  d.strategy = learner_.strategy_name(d.choice.strategy);
  d.interest = learner_.InterestMapJson();
  return d;
}

void LocalCuriosity::Report(int task, int strategy, double competence) { learner_.Report(task, strategy, competence); }

nlohmann::json LocalCuriosity::SaveState() { return learner_.StateToJson(); }

void LocalCuriosity::RestoreState(const nlohmann::json& state) { learner_.StateFromJson(state); }

}  // namespace macsi::experiments
