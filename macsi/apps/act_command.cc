// `macsi act`: runs one robot action in a scene and writes what happened: pre and post RGB-D
// frames, a frame strip and a short video of the overhead camera, and outcome.json.
// `macsi calibrate`: the robot calibrates the overhead camera with its hand marker.
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <spdlog/spdlog.h>

#include "macsi/action/calibration.h"
#include "macsi/action/executor.h"
#include "macsi/apps/commands.h"
#include "macsi/apps/list_option.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/sim/world.h"
#include "macsi/sim/world_query.h"

namespace macsi::apps {

namespace {

namespace fs = std::filesystem;

Vec3 ParsePoint(const std::string& text, const char* option) {
  const auto parts = SplitList(text);
  if (parts.size() != 3) Fail(option, " expects X,Y,Z in metres (robot frame), got '", text, "'");
  Vec3 p;
  for (int i = 0; i < 3; ++i) {
    try {
      size_t used = 0;
      p[i] = std::stod(parts[i], &used);
      if (used != parts[i].size()) throw std::invalid_argument(parts[i]);
    } catch (const std::exception&) {
      Fail(option, ": '", parts[i], "' is not a number");
    }
  }
  return p;
}

// Tiles frames into one image, `columns` wide.
cv::Mat Strip(const std::vector<cv::Mat>& frames, int columns) {
  if (frames.empty()) return {};
  const int w = frames[0].cols, h = frames[0].rows;
  const int n = static_cast<int>(frames.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  cv::Mat strip(rows * h, cols * w, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < n; ++i) frames[i].copyTo(strip(cv::Rect((i % cols) * w, (i / cols) * h, w, h)));
  return strip;
}

}  // namespace

void AddActCommand(CLI::App& app) {
  struct Options {
    std::string action, at, object, arm, scene, objects = "green_box", place, label, text, out, config;
    std::vector<std::string> params;
    uint64_t seed = 1;
    double frame_period = 0.1;
    bool list = false, audio = false, noise = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("act", "Run one robot action in a scene; write pre/post RGB-D frames, strip.png, "
                                        "video.avi and outcome.json");
  cmd->add_option("action", opt->action, "Action type (see --list)");
  cmd->add_flag("--list", opt->list, "List the actions with their parameters and exit");
  cmd->add_option("--at", opt->at, "Target X,Y,Z in the robot frame, metres");
  cmd->add_option("--object", opt->object, "Target an object of the scene by id (its position, looked up for you)");
  cmd->add_option("--arm", opt->arm, "left|right (default: chosen from the target)")->check(CLI::IsMember({"left", "right"}));
  auto* scene = cmd->add_option("--scene", opt->scene, "Scene YAML file")->check(CLI::ExistingFile);
  cmd->add_option("--objects", opt->objects, "Without --scene: comma-separated object ids placed on the table")
      ->excludes(scene)
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed of the --objects placement")->capture_default_str();
  cmd->add_option("--param", opt->params, "Chain parameter override NAME=VALUE (repeatable)");
  cmd->add_option("--place", opt->place, "The point `place` (put_on), X,Y,Z");
  cmd->add_option("--label", opt->label, "The object's name for speech (default: the object id)");
  cmd->add_option("--text", opt->text, "Text of a speak action");
  cmd->add_option("--config", opt->config, "YAML with `body:` (MujocoBodyConfig) and `executor:` (ExecutorConfig) maps");
  cmd->add_flag("--audio", opt->audio, "Also synthesise the speech to WAV files (espeak-ng) in OUT/speech");
  cmd->add_flag("--noise", opt->noise, "Depth noise in the written frames");
  cmd->add_option("--frame-period", opt->frame_period, "Simulated seconds between strip/video frames")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder");
  cmd->callback([opt] {
    body::MujocoBodyConfig body_config;
    action::ExecutorConfig exec_config;
    if (!opt->config.empty()) {
      YamlReader r(LoadYamlFile(opt->config), opt->config);
      r.Section("body", [&](YamlReader& b) { body_config.Read(b); });
      r.Section("executor", [&](YamlReader& e) { exec_config.Read(e); });
      r.Finish();
    }
    const action::ChainLibrary chains = action::ChainLibrary::Builtin();
    if (opt->list) {
      for (const std::string& name : chains.names()) {
        const action::ChainSpec& c = chains.Get(name);
        std::string params;
        for (const auto& [p, e] : chains.AllParams(name)) params += (params.empty() ? "" : ", ") + p + "=" + e.text();
        std::printf("%-20s %s\n%-20s   parameters: %s\n", name.c_str(), c.doc.c_str(), "", params.empty() ? "none" : params.c_str());
      }
      return;
    }
    if (opt->action.empty()) Fail("act: give an ACTION (see `macsi act --list`)");
    if (opt->out.empty()) Fail("act: --out DIR is required");
    chains.Get(opt->action);  // unknown actions fail before the world is built
    if (opt->at.empty() == opt->object.empty() && opt->action != "speak" && opt->action != "home")
      Fail("act: give exactly one of --at X,Y,Z or --object ID");

    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    sim::SceneSpec spec = opt->scene.empty() ? sim::MakeTableScene(SplitList(opt->objects), cat, opt->seed)
                                             : sim::ReadSceneYaml(opt->scene);
    spec.camera.noise = opt->noise;
    auto world = sim::World::Create(spec, cat);
    body::MujocoBody body(*world, body_config);
    const fs::path out(opt->out);
    EnsureDirectory(out);
    if (opt->audio) exec_config.speech.audio_dir = out / "speech";
    action::ActionExecutor executor(body, exec_config, chains);

    action::ActionRequest request;
    request.type = opt->action;
    request.text = opt->text;
    request.label = opt->label;
    if (!opt->at.empty()) request.target = ParsePoint(opt->at, "--at");
    if (!opt->object.empty()) {
      // a convenience of this command: the object's position as the caregiver sees it, aimed
      // like a visible-surface centroid (2/3 of its height); its top for the approach
      const sim::WorldQuery query(*world);
      const Vec3 p = query.ObjectPose(opt->object).translation();
      const double top = query.ObjectTopHeight(opt->object);
      request.target = Vec3(p.x(), p.y(), 2.0 / 3.0 * top);
      for (const auto& [name, e] : chains.AllParams(opt->action))
        if (name == "object_top") request.params["object_top"] = top;
      if (request.label.empty()) request.label = world->object_spec(opt->object).name;
    }
    if (!opt->arm.empty()) request.arm = opt->arm == "left" ? Arm::kLeft : Arm::kRight;
    if (!opt->place.empty()) request.points["place"] = ParsePoint(opt->place, "--place");
    for (const std::string& kv : opt->params) {
      const auto eq = kv.find('=');
      if (eq == std::string::npos) Fail("--param expects NAME=VALUE, got '", kv, "'");
      try {
        request.params[kv.substr(0, eq)] = std::stod(kv.substr(eq + 1));
      } catch (const std::exception&) {
        Fail("--param ", kv.substr(0, eq), ": '", kv.substr(eq + 1), "' is not a number");
      }
    }

    // frames: pre, every frame_period during the action (strip and video), post
    WriteRgbdFrame(out / "pre", world->Render(sim::kOverheadCamera));
    std::vector<cv::Mat> frames;
    TimeObserver observer(opt->frame_period, [&](double) { frames.push_back(world->Render(sim::kOverheadCamera).bgr); });
    const action::ActionOutcome outcome = executor.Execute(request, observer);
    world->StepFor(0.5);  // let the scene come to rest
    WriteRgbdFrame(out / "post", world->Render(sim::kOverheadCamera));

    if (!frames.empty()) {
      std::vector<cv::Mat> small;
      const int every = std::max(1, static_cast<int>(frames.size()) / 24);
      for (size_t i = 0; i < frames.size(); i += every) {
        cv::Mat s;
        cv::resize(frames[i], s, cv::Size(frames[i].cols / 2, frames[i].rows / 2));
        small.push_back(s);
      }
      cv::imwrite((out / "strip.png").string(), Strip(small, 6));
      cv::VideoWriter video((out / "video.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'),
                            1.0 / opt->frame_period, frames[0].size());
      if (video.isOpened()) {
        for (const cv::Mat& f : frames) video.write(f);
      } else {
        spdlog::warn("act: cannot write {}", (out / "video.avi").string());
      }
    }
    nlohmann::json j;
    j["request"] = action::ToJson(request);
    j["outcome"] = action::ToJson(outcome);
    j["scene"] = sim::SceneToYaml(spec);
    WriteFileAtomic(out / "outcome.json", j.dump(2) + "\n");
    std::printf("%s with the %s arm: %s%s%s, %.2f s simulated\n", outcome.type.c_str(), ArmName(outcome.arm),
                outcome.success ? "success" : "failure",
                outcome.reflex != action::Reflex::kNone ? (std::string(", reflex ") + action::ReflexName(outcome.reflex)).c_str() : "",
                outcome.message.empty() ? "" : (" (" + outcome.message + ")").c_str(), outcome.duration_s);
  });
}

void AddCalibrateCommand(CLI::App& app) {
  struct Options {
    std::string out, arm = "right", config;
    bool noise = true;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("calibrate", "The robot calibrates the overhead RGB-D camera with the marker on its hand: "
                                              "writes calibration.json (T_robot_camera, residual, error to the nominal pose)");
  cmd->add_option("--arm", opt->arm, "left|right")->check(CLI::IsMember({"left", "right"}))->capture_default_str();
  cmd->add_option("--config", opt->config, "CalibrationConfig YAML");
  cmd->add_option("--noise", opt->noise, "Depth noise on the frames (true|false)")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->callback([opt] {
    action::CalibrationConfig config;
    if (!opt->config.empty()) {
      YamlReader r(LoadYamlFile(opt->config), opt->config);
      config.Read(r);
    }
    config.arm = opt->arm == "left" ? Arm::kLeft : Arm::kRight;
    if (config.arm == Arm::kLeft)
      for (Vec3& p : config.hand_positions) p.y() = -p.y();  // the defaults mirrored
    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    sim::SceneSpec spec;  // an empty table
    spec.camera.noise = opt->noise;
    auto world = sim::World::Create(spec, cat);
    body::MujocoBody body(*world);
    TimeObserver none;
    const action::CalibrationResult result = action::CalibrateCamera(
        body, [&] { return world->Render(sim::kOverheadCamera); }, config, none);
    // the nominal pose, for comparison only (the routine never sees it)
    const Pose nominal = world->Camera(sim::kOverheadCamera).T_robot_camera;
    nlohmann::json j = action::ToJson(result);
    j["nominal_T_robot_camera"] = ToRowMajor(nominal);
    j["error_to_nominal_translation_m"] = (result.T_robot_camera.translation() - nominal.translation()).norm();
    j["error_to_nominal_rotation_rad"] =
        Eigen::AngleAxisd(result.T_robot_camera.linear() * nominal.linear().transpose()).angle();
    EnsureDirectory(opt->out);
    WriteFileAtomic(fs::path(opt->out) / "calibration.json", j.dump(2) + "\n");
    std::printf("calibration: %s, %d detections, rms residual %.4f m (max %.4f), error to nominal %.4f m, %.4f rad\n",
                result.ok ? "ok" : result.message.c_str(), result.detections, result.rms_residual_m,
                result.max_residual_m, j["error_to_nominal_translation_m"].get<double>(),
                j["error_to_nominal_rotation_rad"].get<double>());
  });
}

}  // namespace macsi::apps
