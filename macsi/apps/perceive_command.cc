// `macsi perceive`: runs Perception I (workspace, proto-objects, entity tracking, categories) over
// a recorded RGB-D or colour sequence and writes what it sees: annotated frames as in the paper's
// Fig. 4 (ids and h, o, r, r+o), entities.jsonl (one line per frame) and masks/<frame>.png
// (uint16, pixel = entity id, 0 = none).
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
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/proprioception.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/middleware/bag.h"
#include "macsi/perception/categories/scene_perception.h"
#include "macsi/perception/motion/config_io.h"
#include "macsi/perception/motion/frame_sources.h"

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
  out.frame_name = [](const RgbdFrame& f) {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06lld", static_cast<long long>(f.index));
    return std::string(name);
  };
  return out;
}

// The source kinds of --source KIND:ARG, one line each. A simulated scene is one more line,
// {"sim", OpenSim}, with an opener that also returns the robot's proprioception per frame.
std::map<std::string, SourceOpener> SourceOpeners() {
  return {
      {"images", OpenImages},
      {"video", OpenVideo},
      {"bag", OpenBag},
  };
}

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
};

void Run(const PerceiveOptions& o) {
  const auto colon = o.source.find(':');
  const std::map<std::string, SourceOpener> openers = SourceOpeners();
  std::string kinds;
  for (const auto& [k, _] : openers) kinds += (kinds.empty() ? "" : ", ") + k;
  if (colon == std::string::npos || colon == 0 || colon + 1 == o.source.size())
    Fail("--source '", o.source, "': expected KIND:ARG with KIND one of ", kinds);
  const std::string kind = o.source.substr(0, colon), arg = o.source.substr(colon + 1);
  const auto opener = openers.find(kind);
  if (opener == openers.end()) Fail("--source '", o.source, "': unknown kind '", kind, "' (known: ", kinds, ")");

  FrameSourceOptions so;
  if (!o.depth_dir.empty()) so.depth_dir = o.depth_dir;
  if (!o.camera_json.empty()) so.camera_json = o.camera_json;
  so.first_frame = o.first;
  so.last_frame = o.last;
  so.fps = o.fps;
  OpenedSource src = opener->second(arg, so);

  perception::ScenePerceptionConfig config;
  if (!o.config_yaml.empty())
    config = perception::LoadConfig<perception::ScenePerceptionConfig>(LoadYamlFile(o.config_yaml), o.config_yaml);

  const fs::path out(o.out_dir);
  EnsureDirectory(out / "masks");
  if (o.annotated) EnsureDirectory(out / "annotated");
  WriteFileAtomic(out / "perception_config.yaml", perception::ConfigToYaml(config));
  std::ofstream jsonl(out / "entities.jsonl");
  if (!jsonl) Fail("cannot write ", (out / "entities.jsonl").string());

  perception::ScenePerception perception(config);
  int64_t frames = 0;
  double total_ms = 0;
  nlohmann::json categories = nlohmann::json::object();  // entity id -> its latest category
  while (std::optional<RgbdFrame> frame = src.source->Next()) {
    const auto t0 = std::chrono::steady_clock::now();
    const perception::SceneEntities scene = perception.Process(*frame, src.proprioception(*frame));
    total_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    const std::string name = src.frame_name(*frame);
    jsonl << perception::ToJson(scene, name).dump() << "\n";
    if (!cv::imwrite((out / "masks" / (name + ".png")).string(), scene.labels))
      Fail("cannot write ", (out / "masks" / (name + ".png")).string());
    if (o.annotated && !cv::imwrite((out / "annotated" / (name + ".png")).string(),
                                    perception::DrawSceneEntities(frame->bgr, scene)))
      Fail("cannot write annotated frame for ", name);
    for (const perception::SceneEntity& e : scene.entities)
      categories[std::to_string(e.id)] = perception::CategoryName(e.category);
    ++frames;
    if (frames % 100 == 0) spdlog::info("perceive: {} frames, {:.1f} ms per frame", frames, total_ms / frames);
  }
  if (frames == 0) Fail("--source '", o.source, "' gave no frames");
  jsonl.close();
  nlohmann::json summary;
  summary["source"] = src.source->Describe();
  summary["frames"] = frames;
  summary["ms_per_frame"] = total_ms / frames;
  summary["last_category_of_entity"] = categories;
  WriteFileAtomic(out / "summary.json", summary.dump(2) + "\n");
  std::printf("%s\n", summary.dump().c_str());
}

}  // namespace

void AddPerceiveCommand(CLI::App& app) {
  auto o = std::make_shared<PerceiveOptions>();
  auto* cmd = app.add_subcommand(
      "perceive", "Proto-objects, entity tracking and robot/human/object categories over a recorded sequence");
  cmd->add_option("--source", o->source,
                  "images:DIR (rgb/ or colour images, optional depth/, camera.json), video:FILE or bag:DIR "
                  "(a rosbag2 bag of camera topics, `macsi record`)")
      ->required();
  cmd->add_option("--depth", o->depth_dir, "Folder of 16-bit millimetre depth PNGs (overrides DIR/depth)");
  cmd->add_option("--camera", o->camera_json, "camera.json (fx, fy, cx, cy[, T_robot_camera])");
  cmd->add_option("--config", o->config_yaml, "Perception config (YAML; unknown keys are errors)");
  cmd->add_option("--out", o->out_dir, "Output folder")->required();
  cmd->add_option("--first", o->first, "First frame index")->capture_default_str();
  cmd->add_option("--last", o->last, "Last frame index (-1 = all)")->capture_default_str();
  cmd->add_option("--fps", o->fps, "Frame rate for time stamps (0 = the video's, else 30)")->capture_default_str();
  cmd->add_flag("!--no-annotated", o->annotated, "Do not write annotated frames");
  cmd->callback([o] { Run(*o); });
}

}  // namespace macsi::apps
