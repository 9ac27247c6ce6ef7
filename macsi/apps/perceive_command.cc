// `macsi perceive`: runs Perception I (workspace, proto-objects, entity tracking, categories) over
// a recorded RGB-D or colour sequence, or the simulated world, and writes what it sees: annotated
// frames as in the paper's Fig. 4 (ids and h, o, r, r+o), entities.jsonl (one line per frame) and
// masks/<frame>.png (uint16, pixel = entity id, 0 = none). In the simulated world the robot's
// proprioception goes with every frame; `--scenario fig4` scripts the paper's Fig. 4 there (the
// robot shows its hand, the caregiver puts an object down, the robot takes it where it sees it).
#include <chrono>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/proprioception.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/experiments/fig4_scenario.h"
#include "macsi/middleware/bag.h"
#include "macsi/perception/categories/scene_perception.h"
#include "macsi/perception/motion/config_io.h"
#include "macsi/perception/motion/frame_sources.h"
#include "macsi/sim/camera_source.h"
#include "macsi/sim/world.h"

namespace macsi::apps {

namespace {

namespace fs = std::filesystem;
using perception::FrameSourceOptions;

// An opened source: its frames, the name each frame's outputs get, and the robot's reading for a
// frame (null for recorded data without a robot).
struct OpenedSource {
  std::unique_ptr<RgbdSource> source;
  std::function<std::string(const RgbdFrame&)> frame_name;
  std::function<const Proprioception*(const RgbdFrame&)> proprioception = [](const RgbdFrame&) {
    return static_cast<const Proprioception*>(nullptr);
  };
};
using SourceOpener = std::function<OpenedSource(const std::string& arg, const FrameSourceOptions&)>;

struct PerceiveOptions {
  std::string source;
  std::string depth_dir;
  std::string camera_json;
  std::string config_yaml;
  std::string out_dir;
  int64_t first = 0;
  int64_t last = -1;
  double fps = 0;
  bool annotated = true;
  // the simulated world (sim:SCENE)
  std::string scenario = "still";
  std::string object;
  std::string side;
  int64_t frames = 90;
  std::string noise = "on";
  uint64_t seed = 1;
};

std::string IndexedName(const RgbdFrame& f) {
  char name[32];
  std::snprintf(name, sizeof(name), "frame_%06lld", static_cast<long long>(f.index));
  return name;
}

// The simulated world of a scene file, depth noise as --noise says.
std::unique_ptr<sim::World> SimWorld(const std::string& scene_file, const PerceiveOptions& o) {
  sim::SceneSpec scene = sim::ReadSceneYaml(scene_file);
  scene.camera.noise = o.noise == "on";
  return sim::World::Create(scene, sim::LoadDefaultCatalogue());
}

// A still simulated scene: the overhead camera at its rate, with the robot's body holding its
// rest posture and sensing its proprioception at every frame.
class SimStillSource final : public RgbdSource {
 public:
  SimStillSource(const std::string& scene_file, const PerceiveOptions& o)
      : world_(SimWorld(scene_file, o)),
        body_(*world_),
        camera_(*world_, sim::kOverheadCamera, o.frames),
        description_("sim:" + scene_file) {}
  std::optional<RgbdFrame> Next() override {
    std::optional<RgbdFrame> f = camera_.Next();
    if (!f) return f;
    f->index = produced_++;
    proprioception_ = body_.Sense();
    return f;
  }
  std::string Describe() const override { return description_; }
  const Proprioception* proprioception() const { return &proprioception_; }

 private:
  std::unique_ptr<sim::World> world_;
  body::MujocoBody body_;
  sim::CameraSource camera_;
  std::string description_;
  int64_t produced_ = 0;
  Proprioception proprioception_;
};

OpenedSource OpenSim(const std::string& scene_file, const PerceiveOptions& o) {
  if (o.frames < 1) Fail("--frames must be at least 1");
  auto src = std::make_unique<SimStillSource>(scene_file, o);
  const SimStillSource* raw = src.get();
  OpenedSource out;
  out.frame_name = IndexedName;
  out.proprioception = [raw](const RgbdFrame&) { return raw->proprioception(); };
  out.source = std::move(src);
  return out;
}

OpenedSource OpenImages(const std::string& dir, const FrameSourceOptions& options) {
  auto src = std::make_unique<perception::ImageFolderSource>(dir, options);
  const perception::ImageFolderSource* raw = src.get();
  OpenedSource out;
  out.frame_name = [raw](const RgbdFrame& f) { return raw->FrameName(f.index); };
  out.source = std::move(src);
  return out;
}

OpenedSource OpenVideo(const std::string& file, const FrameSourceOptions& options) {
  OpenedSource out;
  out.source = std::make_unique<perception::VideoFileSource>(file, options);
  out.frame_name = [](const RgbdFrame& f) { return perception::VideoFileSource::FrameName(f.index); };
  return out;
}

// A rosbag2 bag of camera topics (`macsi record`): frames in time order, named by their index.
OpenedSource OpenBag(const std::string& dir, const FrameSourceOptions&) {
  OpenedSource out;
  out.source = std::make_unique<middleware::BagRgbdSource>(dir);
  out.frame_name = IndexedName;
  return out;
}

// The source kinds of --source KIND:ARG, one line each.
std::map<std::string, SourceOpener> SourceOpeners(const PerceiveOptions& o) {
  return {
      {"images", OpenImages},
      {"video", OpenVideo},
      {"bag", OpenBag},
      {"sim", [&o](const std::string& scene, const FrameSourceOptions&) { return OpenSim(scene, o); }},
  };
}

// The outputs of a run: one entities.jsonl line, a label image and an annotated frame per frame,
// then summary.json.
class Outputs {
 public:
  Outputs(const PerceiveOptions& o, const perception::ScenePerceptionConfig& config) : out_(o.out_dir), annotated_(o.annotated) {
    EnsureDirectory(out_ / "masks");
    if (annotated_) EnsureDirectory(out_ / "annotated");
    WriteFileAtomic(out_ / "perception_config.yaml", perception::ConfigToYaml(config));
    jsonl_.open(out_ / "entities.jsonl");
    if (!jsonl_) Fail("cannot write ", (out_ / "entities.jsonl").string());
  }
  void Write(const RgbdFrame& frame, const perception::SceneEntities& scene, const std::string& name, double ms) {
    total_ms_ += ms;
    jsonl_ << perception::ToJson(scene, name).dump() << "\n";
    if (!cv::imwrite((out_ / "masks" / (name + ".png")).string(), scene.labels))
      Fail("cannot write ", (out_ / "masks" / (name + ".png")).string());
    if (annotated_ && !cv::imwrite((out_ / "annotated" / (name + ".png")).string(),
                                   perception::DrawSceneEntities(frame.bgr, scene)))
      Fail("cannot write annotated frame for ", name);
    for (const perception::SceneEntity& e : scene.entities)
      categories_[std::to_string(e.id)] = perception::CategoryName(e.category);
    ++frames_;
    if (frames_ % 100 == 0) spdlog::info("perceive: {} frames, {:.1f} ms per frame", frames_, total_ms_ / frames_);
  }
  // Writes summary.json (plus `extra`'s keys) and prints it.
  void Finish(const std::string& source, const std::string& description, nlohmann::json extra = nlohmann::json::object()) {
    if (frames_ == 0) Fail("--source '", source, "' gave no frames");
    jsonl_.close();
    nlohmann::json summary = std::move(extra);
    summary["source"] = description;
    summary["frames"] = frames_;
    summary["ms_per_frame"] = total_ms_ / frames_;
    summary["last_category_of_entity"] = categories_;
    WriteFileAtomic(out_ / "summary.json", summary.dump(2) + "\n");
    std::printf("%s\n", summary.dump().c_str());
  }
  const fs::path& dir() const { return out_; }

 private:
  fs::path out_;
  bool annotated_;
  std::ofstream jsonl_;
  int64_t frames_ = 0;
  double total_ms_ = 0;
  nlohmann::json categories_ = nlohmann::json::object();  // entity id -> its latest category
};

double MsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// --scenario fig4: the scripted Fig. 4 in the scene's world; perception runs inside the scenario
// (the robot takes the object where its perception sees it).
void RunFig4(const std::string& scene_file, const PerceiveOptions& o, const perception::ScenePerceptionConfig& config) {
  std::unique_ptr<sim::World> world = SimWorld(scene_file, o);
  experiments::Fig4ScenarioConfig sc;
  sc.object = o.object;
  sc.side = o.side;
  sc.seed = o.seed;
  sc.perception = config;
  Outputs out(o, config);
  auto t0 = std::chrono::steady_clock::now();
  const experiments::Fig4Outcome outcome =
      experiments::RunFig4Scenario(*world, sc, [&](const experiments::ScenarioFrame& f) {
        out.Write(f.frame, f.scene, IndexedName(f.frame), MsSince(t0));
        t0 = std::chrono::steady_clock::now();
      });
  const nlohmann::json j = experiments::ToJson(outcome);
  WriteFileAtomic(out.dir() / "outcome.json", j.dump(2) + "\n");
  if (!outcome.success) spdlog::warn("fig4 scenario: {}", outcome.message);
  out.Finish(o.source, "sim:" + scene_file + " (scenario fig4)",
             {{"scenario", "fig4"}, {"object", outcome.object}, {"success", outcome.success},
              {"message", outcome.message}, {"phases", j.at("phases")}});
}

void Run(const PerceiveOptions& o) {
  const auto colon = o.source.find(':');
  const std::map<std::string, SourceOpener> openers = SourceOpeners(o);
  std::string kinds;
  for (const auto& [k, _] : openers) kinds += (kinds.empty() ? "" : ", ") + k;
  if (colon == std::string::npos || colon == 0 || colon + 1 == o.source.size())
    Fail("--source '", o.source, "': expected KIND:ARG with KIND one of ", kinds);
  const std::string kind = o.source.substr(0, colon), arg = o.source.substr(colon + 1);
  const auto opener = openers.find(kind);
  if (opener == openers.end()) Fail("--source '", o.source, "': unknown kind '", kind, "' (known: ", kinds, ")");
  if (o.scenario != "still" && kind != "sim") Fail("--scenario ", o.scenario, " needs --source sim:SCENE");

  perception::ScenePerceptionConfig config;
  if (!o.config_yaml.empty())
    config = perception::LoadConfig<perception::ScenePerceptionConfig>(LoadYamlFile(o.config_yaml), o.config_yaml);
  if (o.scenario == "fig4") return RunFig4(arg, o, config);

  FrameSourceOptions so;
  if (!o.depth_dir.empty()) so.depth_dir = o.depth_dir;
  if (!o.camera_json.empty()) so.camera_json = o.camera_json;
  so.first_frame = o.first;
  so.last_frame = o.last;
  so.fps = o.fps;
  OpenedSource src = opener->second(arg, so);

  Outputs out(o, config);
  perception::ScenePerception perception(config);
  while (std::optional<RgbdFrame> frame = src.source->Next()) {
    const auto t0 = std::chrono::steady_clock::now();
    const perception::SceneEntities scene = perception.Process(*frame, src.proprioception(*frame));
    out.Write(*frame, scene, src.frame_name(*frame), MsSince(t0));
  }
  out.Finish(o.source, src.source->Describe());
}

}  // namespace

void AddPerceiveCommand(CLI::App& app) {
  auto o = std::make_shared<PerceiveOptions>();
  auto* cmd = app.add_subcommand(
      "perceive",
      "Proto-objects, entity tracking and robot/human/object categories over a recorded sequence or the "
      "simulated world");
  cmd->add_option("--source", o->source,
                  "sim:SCENE (a scene YAML file: the simulated overhead sensor, with the robot's "
                  "proprioception), images:DIR (rgb/ or colour images, optional depth/, camera.json), "
                  "video:FILE or bag:DIR (a rosbag2 bag of camera topics, `macsi record`)")
      ->required();
  cmd->add_option("--depth", o->depth_dir, "Folder of 16-bit millimetre depth PNGs (overrides DIR/depth)");
  cmd->add_option("--camera", o->camera_json, "camera.json (fx, fy, cx, cy[, T_robot_camera])");
  cmd->add_option("--config", o->config_yaml, "Perception config (YAML; unknown keys are errors)");
  cmd->add_option("--out", o->out_dir, "Output folder")->required();
  cmd->add_option("--first", o->first, "images, video: first frame index")->capture_default_str();
  cmd->add_option("--last", o->last, "images, video: last frame index (-1 = all)")->capture_default_str();
  cmd->add_option("--fps", o->fps, "images, video: frame rate for time stamps (0 = the video's, else 30)")->capture_default_str();
  cmd->add_flag("!--no-annotated", o->annotated, "Do not write annotated frames");
  cmd->add_option("--scenario", o->scenario,
                  "sim: still (the scene as it is, --frames frames) or fig4 (the paper's Fig. 4: the robot "
                  "shows its hand, the caregiver puts --object on the table, the robot takes it at the "
                  "centroid its perception gives and lifts it; also writes outcome.json)")
      ->check(CLI::IsMember({"still", "fig4"}))
      ->capture_default_str();
  cmd->add_option("--object", o->object, "sim, fig4: the object the caregiver presents (default: the scene's first)");
  cmd->add_option("--side", o->side, "sim, fig4: the resting side she puts it on (default: her choice)");
  cmd->add_option("--frames", o->frames, "sim, still: number of frames (at the scene's camera rate)")
      ->capture_default_str();
  cmd->add_option("--noise", o->noise, "sim: Kinect-like depth noise (overrides the scene's camera setting)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  cmd->add_option("--seed", o->seed, "sim, fig4: seed of the caregiver's choices (side, heading, place)")
      ->capture_default_str();
  cmd->callback([o] { Run(*o); });
}

}  // namespace macsi::apps
