#include "macsi/experiments/curiosity_experiment.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/curiosity/competence.h"
#include "macsi/curiosity/learner.h"
#include "macsi/experiments/curiosity_modules.h"
#include "macsi/experiments/progress.h"
#include "macsi/experiments/run_files.h"
#include "macsi/experiments/table_axis.h"
#include "macsi/memory/episodic_memory.h"
#include "macsi/perception/appearance/appearance_model.h"
#include "macsi/sim/world.h"

namespace macsi::experiments {

namespace fs = std::filesystem;
using nlohmann::json;

// ---- configuration ----

appearance::AppearanceConfig CuriosityExperimentConfig::DefaultAppearance() {
  appearance::AppearanceConfig c;
  c.recognition.new_view_likelihood = 0.07;
  return c;
}

std::vector<curiosity::StrategySpec> CuriosityExperimentConfig::DefaultStrategies() {
  std::vector<curiosity::StrategySpec> s = curiosity::DefaultStrategies();
  for (curiosity::StrategySpec& spec : s) {
    if (spec.name == "push") {
      spec.parameters.discrete.push_back({"side", {"left", "right"}});
      spec.parameters.continuous.push_back({"stroke", 0.04, 0.12});
      spec.parameters.continuous.push_back({"push_level", 0.4, 1.1});
    } else if (spec.name == "take_lift_throw") {
      spec.parameters.continuous.push_back({"drop_height", 0.06, 0.2});
      spec.parameters.continuous.push_back({"release_tilt", 0.0, 1.4});
    } else if (spec.name == "ask_human") {
      spec.parameters.discrete.push_back({"request", {"show", "manipulate"}});
    }
  }
  return s;
}

void CuriosityExperimentConfig::Validate() const {
  if (strategy != "sgim" && strategy != "random")
    Fail("experiment config: strategy must be sgim or random, not '", strategy, "'");
  caregiver::ParseTeacherProfile(teacher);
  if (competence_likelihood != "probability" && competence_likelihood != "cosine")
    Fail("experiment config: competence_likelihood must be probability or cosine, not '", competence_likelihood, "'");
  if (competence_unknown != "c1" && competence_unknown != "ranked")
    Fail("experiment config: competence_unknown must be c1 or ranked, not '", competence_unknown, "'");
  if (objects.empty()) Fail("experiment config: no objects");
  if (steps < 1) Fail("experiment config: steps must be >= 1");
  if (eval_every < 1) Fail("experiment config: eval_every must be >= 1");
  if (evaldb_images < static_cast<int>(objects.size()))
    Fail("experiment config: evaldb_images must be at least the number of objects");
  // every parameter of the default spaces is one the loop reads from the strategy's samples; a
  // missing one would only fail at the first step that chose the strategy
  for (const curiosity::StrategySpec& needed : DefaultStrategies()) {
    const curiosity::StrategySpec* spec = nullptr;
    for (const curiosity::StrategySpec& s : curiosity.strategies)
      if (s.name == needed.name) spec = &s;
    if (!spec) Fail("experiment config: curiosity strategies must include '", needed.name, "'");
    std::vector<std::string> names;
    for (const auto& c : needed.parameters.continuous) names.push_back(c.name);
    for (const auto& d : needed.parameters.discrete) names.push_back(d.name);
    for (const std::string& p : names)
      if (!spec->parameters.Has(p))
        Fail("experiment config: curiosity strategy '", needed.name, "' needs a parameter '", p, "' in its parameter space");
  }
  curiosity.Validate("experiment config: curiosity");
  caregiver.Validate();
}

namespace {

CuriosityExperimentConfig WithDefaults() {
  CuriosityExperimentConfig c;
  c.curiosity.strategies = CuriosityExperimentConfig::DefaultStrategies();
  return c;
}

}  // namespace

CuriosityExperimentConfig ReadCuriosityExperimentConfig(const fs::path& path) {
  return ReadCuriosityExperimentConfig(LoadYamlFile(path), path.string());
}

CuriosityExperimentConfig ReadCuriosityExperimentConfigText(const std::string& yaml, const std::string& context) {
  YAML::Node node;
  try {
    node = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    Fail(context, ": malformed YAML: ", e.what());
  }
  return ReadCuriosityExperimentConfig(node, context);
}

CuriosityExperimentConfig ReadCuriosityExperimentConfig(const YAML::Node& node, const std::string& context) {
  CuriosityExperimentConfig c = WithDefaults();
  YamlReader r(node, context);
  r.Read("strategy", &c.strategy);
  r.Read("teacher", &c.teacher);
  r.Read("objects", &c.objects);
  r.Read("steps", &c.steps);
  r.Read("seed", &c.seed);
  r.Read("eval_every", &c.eval_every);
  r.Read("evaldb", &c.evaldb);
  r.Read("evaldb_seed", &c.evaldb_seed);
  r.Read("evaldb_images", &c.evaldb_images);
  r.Read("settle_s", &c.settle_s);
  r.Read("competence_likelihood", &c.competence_likelihood);
  r.Read("competence_unknown", &c.competence_unknown);
  r.Section("curiosity", [&](YamlReader& sub) { c.curiosity.Read(sub); });
  r.Section("caregiver", [&](YamlReader& sub) { c.caregiver.Read(sub); });
  r.Section("action", [&](YamlReader& sub) { c.action.Read(sub); });
  // an appearance map overrides the experiment's appearance defaults (its new-view likelihood
  // included), not the module's
  r.Section("appearance", [&](YamlReader& sub) { c.appearance = appearance::ReadAppearanceConfig(sub, c.appearance); });
  r.Finish();
  return c;
}

json ToJson(const CuriosityExperimentConfig& c) {
  json j;
  j["strategy"] = c.strategy;
  j["teacher"] = c.teacher;
  j["objects"] = c.objects;
  j["steps"] = c.steps;
  j["seed"] = c.seed;
  j["eval_every"] = c.eval_every;
  j["evaldb"] = c.evaldb;
  j["evaldb_seed"] = c.evaldb_seed;
  j["evaldb_images"] = c.evaldb_images;
  j["settle_s"] = c.settle_s;
  j["reach_box"] = {c.reach_x_min, c.reach_x_max, c.reach_y_min, c.reach_y_max};
  j["competence_likelihood"] = c.competence_likelihood;
  j["competence_unknown"] = c.competence_unknown;
  j["curiosity"] = curiosity::ToJson(c.curiosity);
  j["appearance"] = appearance::AppearanceConfigToYaml(c.appearance);
  return j;
}

// ---- the run ----

namespace {

const char* ActorOf(const std::string& strategy) { return strategy == "ask_human" ? "human" : "robot"; }

// m the hand moves away from the body while it turns before letting go of a throw: a tilted
// object is let go of clear of the robot's torso, which it would otherwise hide in the image
// when it lands near the robot on a tall side (the cubes on end).
constexpr double kThrowReleaseForward = 0.06;

// m, the lowest height of a push stroke's grasp point: the closed hand, a vertical paddle, then
// clears the table by about 1.5 cm.
constexpr double kMinPushHeight = 0.04;

std::vector<curiosity::RankedLabel> Ranked(const appearance::Recognition& rec, bool probability,
                                           bool below_unknown) {
  std::vector<curiosity::RankedLabel> out;
  if (rec.unknown && !below_unknown) return out;
  for (size_t i = 0; i < rec.views.size() && i < 2; ++i)
    out.push_back({rec.views[i].label, probability ? rec.views[i].probability : rec.views[i].likelihood,
                   rec.views[i].label_views});
  return out;
}

// The three best views, also when the answer is "unknown" (the step's recognition_unknown).
json RecognitionJson(const appearance::Recognition& rec) {
  json a = json::array();
  for (size_t i = 0; i < rec.views.size() && i < 3; ++i)
    a.push_back({{"label", rec.views[i].label}, {"likelihood", rec.views[i].likelihood},
                 {"probability", rec.views[i].probability},
                 {"views", rec.views[i].label_views}, {"view", rec.views[i].view}});
  return a;
}

// Everything a resumed run needs besides the model files: the log so far and the loop's own
// variables.
struct LoopState {
  int next_step = 1;      // the step to run next (1-based)
  std::string table_object;  // what the robot asked the caregiver to put on the table
  json steps = json::array();
  json evaluations = json::array();
  double wall_s = 0;      // wall time spent before this process (resumed runs)
  std::string caregiver_rng, loop_rng;
  json memory = json::object();
};

json MemoryToJson(const memory::Snapshot& s) {
  json ents = json::array();
  for (const auto& e : s.entities)
    ents.push_back({{"id", e.id}, {"category", memory::CategoryName(e.category)}, {"label", e.label},
                    {"position", {e.position.x(), e.position.y(), e.position.z()}}, {"last_seen_s", e.last_seen_s},
                    {"on_table", e.on_table}, {"views", e.view_ids}});
  return {{"entities", ents}, {"task", s.current_task}, {"people", s.people_present}, {"step", s.step}};
}

void MemoryFromJson(const json& j, MemoryService& m) {
  if (j.empty()) return;
  for (const auto& e : j.at("entities")) {
    memory::EntityRecord r;
    r.id = e.at("id").get<int64_t>();
    r.category = memory::CategoryFromName(e.at("category").get<std::string>());
    r.label = e.at("label").get<std::string>();
    const auto& p = e.at("position");
    r.position = Vec3(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
    r.last_seen_s = e.at("last_seen_s").get<double>();
    r.on_table = e.at("on_table").get<bool>();
    r.view_ids = e.at("views").get<std::vector<int64_t>>();
    m.Upsert(r);
  }
  m.SetTask(j.at("task").get<std::string>());
  m.SetPeoplePresent(j.at("people").get<std::vector<std::string>>());
  m.SetStep(j.at("step").get<int64_t>());
}

json LoopStateToJson(const LoopState& s) {
  return {{"next_step", s.next_step}, {"table_object", s.table_object}, {"steps", s.steps},
          {"evaluations", s.evaluations}, {"wall_s", s.wall_s}, {"caregiver_rng", s.caregiver_rng},
          {"loop_rng", s.loop_rng}, {"memory", s.memory}};
}

LoopState LoopStateFromJson(const json& j) {
  LoopState s;
  s.next_step = j.at("next_step").get<int>();
  s.table_object = j.at("table_object").get<std::string>();
  s.steps = j.at("steps");
  s.evaluations = j.at("evaluations");
  s.wall_s = j.at("wall_s").get<double>();
  s.caregiver_rng = j.at("caregiver_rng").get<std::string>();
  s.loop_rng = j.at("loop_rng").get<std::string>();
  s.memory = j.at("memory");
  return s;
}

bool InBox(const Vec3& p, const CuriosityExperimentConfig& c) {
  return p.x() >= c.reach_x_min && p.x() <= c.reach_x_max && p.y() >= c.reach_y_min && p.y() <= c.reach_y_max;
}

}  // namespace

std::vector<Vec3> HomeHandPositions(const body::MujocoBodyConfig& config) {
  const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
  auto world = sim::World::Create(sim::SceneSpec{}, catalogue);
  body::MujocoBody body(*world, config);
  const Proprioception p = body.Sense();
  return {p.hand(Arm::kLeft).pose.translation(), p.hand(Arm::kRight).pose.translation()};
}

json RunCuriosityExperiment(const CuriosityExperimentConfig& config_in, const CuriosityRunOptions& options) {
  const CuriosityExperimentConfig config = ResolveCuriosityConfig(config_in);
  LocalRobot robot(config);
  LocalPerception perception(config);
  LocalCuriosity learner(config);
  LocalMemory memory;
  CuriosityModules modules{&robot, &perception, &learner, &memory};
  return RunCuriosityExperiment(config, options, modules);
}

json RunCuriosityExperiment(const CuriosityExperimentConfig& config_in, const CuriosityRunOptions& options,
                            const CuriosityModules& modules) {
  const auto wall_start = std::chrono::steady_clock::now();
  const CuriosityExperimentConfig config = ResolveCuriosityConfig(config_in);
  if (!modules.robot || !modules.perception || !modules.curiosity || !modules.memory)
    Fail("curiosity experiment: a module is missing");
  RobotInterface& robot = *modules.robot;
  PerceptionService& perception = *modules.perception;
  CuriosityService& learner = *modules.curiosity;
  MemoryService& memory = *modules.memory;
  const fs::path out = options.out;
  EnsureDirectory(out);
  RunFiles files(out);
  if (!options.resume && files.HasState())
    Fail("run folder ", out.string(), " holds a run already: give --resume to continue it, or another --out");

  if (!options.evaluator) Fail("curiosity experiment: no evaluator given");
  LoopState state;
  if (options.resume && files.HasState()) {
    const RunFiles::State saved = files.LoadState();
    state = LoopStateFromJson(saved.loop);
    robot.Restore({saved.world, saved.caregiver, state.caregiver_rng});
    perception.RestoreModel(saved.appearance);
    learner.RestoreState(saved.curiosity);
    MemoryFromJson(state.memory, memory);
    spdlog::info("resuming {} at step {} of {}", out.string(), state.next_step, config.steps);
  }

  // the robot senses its body at rest once (its hands' home positions; perception then sets
  // the hands apart with the proprioception of each look)
  const std::vector<Vec3> home_hands = robot.HomeHands();
  spdlog::debug("hands at rest: ({:.3f}, {:.3f}, {:.3f}), ({:.3f}, {:.3f}, {:.3f})", home_hands[0].x(),
                home_hands[0].y(), home_hands[0].z(), home_hands[1].x(), home_hands[1].y(), home_hands[1].z());
  memory.SetPeoplePresent({"caregiver"});

  auto evaluate = [&](int step) {
    json e = perception.Evaluate(options.evaluator);
    e["step"] = step;
    state.evaluations.push_back(e);
  };
  if (state.evaluations.empty()) evaluate(0);

  Progress progress("steps", config.steps, options.progress);
  progress.Update(state.next_step - 1);
  for (int step = state.next_step; step <= config.steps; ++step) {
    robot.BeginStep(step);
    const Decision decision = learner.Choose();
    const curiosity::Choice& choice = decision.choice;
    const std::string& label = decision.task;
    const std::string& strategy = decision.strategy;
    const std::string name = robot.ObjectName(label);
    json rec = {{"step", step}, {"object", label}, {"strategy", strategy}, {"actor", ActorOf(strategy)},
                {"mode", curiosity::ChoiceModeName(choice.mode)}, {"parameters", curiosity::ToJson(choice.parameters)},
                {"interest", decision.interest}};
    memory.SetTask(strategy + " " + label);
    memory.SetStep(step);

    // the object must be on the table and within reach: ask the caregiver for it
    auto look = [&]() {
      StillLook l = robot.Look();
      StillScene scene = perception.Observe(l);
      return std::pair(std::move(l.frame), std::move(scene));
    };
    auto save = [&](const char* moment, const RgbdFrame& f, const StillScene& sc) {
      if (!options.save_frames) return;
      char name[64];
      std::snprintf(name, sizeof(name), "step_%03d_%s.png", step, moment);
      EnsureDirectory(out / "frames");
      cv::imwrite((out / "frames" / name).string(), DrawStillScene(f, sc));
    };
    auto [pre_frame, pre] = look();
    bool need_present = state.table_object != label || !pre.single() || !InBox(pre.single()->centroid_robot, config);
    if (need_present) {
      robot.Say("Please, put the " + name + " on the table");
      rec["present"] = robot.Present(label);
      state.table_object = label;
      robot.Settle(config.settle_s);
      std::tie(pre_frame, pre) = look();
    }
    save("pre", pre_frame, pre);

    // act
    json act;
    if (strategy == "ask_human") {
      const std::string request = choice.parameters.Discrete("request");
      robot.Say("Show me the " + name);
      act = request == "show" ? robot.Show(label) : robot.Manipulate(label);
    } else if (const ObjectCandidate* target = pre.single()) {
      action::ActionRequest req;
      req.label = name;
      req.target = target->centroid_robot;
      if (strategy == "push") {
        req.type = choice.parameters.Discrete("side") == "left" ? "push_left" : "push_right";
        req.params["stroke"] = choice.parameters.Continuous("stroke");
        // the hand pushes at a share of the height the robot sees the object stand: low, it
        // slides it; high, above its centre of mass, it can tip it over onto another side
        req.params["push_height"] = std::max(kMinPushHeight, choice.parameters.Continuous("push_level") * target->height_m);
      } else {
        req.type = "throw";
        // the pads close across the object's long axis as the robot sees it on the table
        req.params["yaw"] = GraspYawAcross(TableAxisOf(SurfacePoints(pre_frame, *target)));
        req.params["drop_height"] = choice.parameters.Continuous("drop_height");
        req.params["release_tilt"] = choice.parameters.Continuous("release_tilt");
        req.params["release_forward"] = kThrowReleaseForward;
      }
      act = robot.Execute(req);
      act["request"] = action::ToJson(req);
    } else {
      act = {{"skipped", pre.objects.empty() ? "no object entity at pre" : "several object entities at pre"}};
    }
    rec["action"] = act;
    robot.Settle(config.settle_s);

    // post: recognise first (competence), then learn under the name the robot asked for
    auto [post_frame, post] = look();
    save("post", post_frame, post);
    double gamma = config.curiosity.c1;
    if (const ObjectCandidate* obj = post.single()) {
      const appearance::Recognition recognition = perception.Recognize(0);
      const std::vector<curiosity::RankedLabel> ranked =
          Ranked(recognition, config.competence_likelihood == "probability", config.competence_unknown == "ranked");
      const curiosity::CompetenceResult c = curiosity::Competence(ranked, label, config.curiosity.c1);
      gamma = c.value;
      rec["recognition"] = RecognitionJson(recognition);
      rec["recognition_unknown"] = recognition.unknown;
      const appearance::LearnOutcome learned = perception.Learn(0, label);
      rec["learned"] = {{"learned", learned.learned}, {"view", learned.view}, {"new_view", learned.new_view}};
      memory::EntityRecord e = memory.EntityLabelled(label).value_or(memory::EntityRecord{});
      if (e.id == 0) e.id = static_cast<int64_t>(memory.Snapshot().entities.size()) + 1;
      e.category = memory::Category::kObject;
      e.label = label;
      e.position = obj->centroid_robot;
      e.last_seen_s = robot.Time();
      e.on_table = true;
      if (learned.learned && std::find(e.view_ids.begin(), e.view_ids.end(), learned.view) == e.view_ids.end())
        e.view_ids.push_back(learned.view);
      memory.Upsert(e);
      rec["post_centroid"] = {obj->centroid_robot.x(), obj->centroid_robot.y(), obj->centroid_robot.z()};
    } else {
      rec["post_entities"] = post.objects.size();
      rec["note"] = post.objects.empty() ? "no object entity at post" : "several object entities at post";
    }
    rec["competence"] = gamma;
    learner.Report(choice.task, choice.strategy, gamma);
    rec["sim_time_s"] = robot.Time();
    state.steps.push_back(rec);
    if (step % config.eval_every == 0 || step == config.steps) evaluate(step);

    // the step boundary: save everything a resumed run needs
    const RobotState robot_state = robot.EndStep();
    state.next_step = step + 1;
    state.caregiver_rng = robot_state.caregiver_rng;
    state.memory = MemoryToJson(memory.Snapshot());
    const double wall = state.wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    json saved_loop = LoopStateToJson(state);
    saved_loop["wall_s"] = wall;
    files.SaveState({robot_state.world, perception.SaveModel(), learner.SaveState(), robot_state.caregiver, saved_loop});
    const json& last_eval = state.evaluations.back();
    if (options.log_steps)
      spdlog::info("step {}/{}: {} {}, competence {:.3f}, correct {}/{}", step, config.steps, strategy, label, gamma,
                   last_eval["correct"].get<int>(), last_eval["total"].get<int>());
    files.WriteResults(ToJson(config), state.steps, state.evaluations, wall, config.objects);
    progress.Update(step, "correct " + std::to_string(last_eval["correct"].get<int>()) + "/" +
                              std::to_string(last_eval["total"].get<int>()));
  }
  progress.Finish();
  const double wall = state.wall_s + std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const json summary = files.WriteResults(ToJson(config), state.steps, state.evaluations, wall, config.objects);
  if (options.plots) files.WritePlots();
  return summary;
}

}  // namespace macsi::experiments
