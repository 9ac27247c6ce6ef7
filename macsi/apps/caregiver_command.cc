// `macsi caregiver present|show|manipulate`: runs one caregiver behaviour and writes a strip of
// overhead frames for humans to check how the hand moves (frames/NNNN.png, strip.png), with the
// behaviour's outcome (outcome.json).
#include <chrono>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/apps/list_option.h"
#include "macsi/caregiver/caregiver.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::apps {

namespace {

// A grid of frames with their times, at most `cols` per row, each scaled to tile_width.
cv::Mat ContactSheet(const std::vector<cv::Mat>& frames, const std::vector<double>& times, int cols, int tile_width) {
  if (frames.empty()) return {};
  const int tw = tile_width, th = frames[0].rows * tile_width / frames[0].cols;
  const int n = static_cast<int>(frames.size()), rows = (n + cols - 1) / cols;
  cv::Mat sheet(rows * th, std::min(n, cols) * tw, CV_8UC3, cv::Scalar(0, 0, 0));
  for (int i = 0; i < n; ++i) {
    cv::Mat tile;
    cv::resize(frames[i], tile, cv::Size(tw, th));
    char label[32];
    std::snprintf(label, sizeof(label), "%.2f s", times[i]);
    cv::putText(tile, label, {4, 16}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {255, 255, 255}, 1, cv::LINE_AA);
    tile.copyTo(sheet(cv::Rect((i % cols) * tw, (i / cols) * th, tw, th)));
  }
  return sheet;
}

}  // namespace

void AddCaregiverCommand(CLI::App& app) {
  struct Options {
    std::string behaviour, object = "red_bear", objects = "gray_dog,violet_sphere,red_bear,yellow_car,cubes";
    std::string teacher = "unbiased", config, out;
    uint64_t seed = 1;
    double period = 0.25;
    int width = 640, height = 480, columns = 8;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("caregiver", "Run one caregiver behaviour and write a strip of overhead frames "
                                              "(frames/NNNN.png, strip.png) and outcome.json");
  cmd->add_option("behaviour", opt->behaviour, "present | show | manipulate")
      ->required()
      ->check(CLI::IsMember({"present", "show", "manipulate"}));
  cmd->add_option("--object", opt->object, "The object to act on")->capture_default_str();
  cmd->add_option("--objects", opt->objects, "Objects of the scene (all start on the shelf)")->capture_default_str();
  cmd->add_option("--teacher", opt->teacher, "unbiased | biased")->check(CLI::IsMember({"unbiased", "biased"}))->capture_default_str();
  cmd->add_option("--caregiver-config", opt->config, "Caregiver YAML (keys of CaregiverConfig)")->check(CLI::ExistingFile);
  cmd->add_option("--seed", opt->seed, "Seed of the scene and of the caregiver's choices")->capture_default_str();
  cmd->add_option("--period", opt->period, "Simulated seconds between frames")->capture_default_str();
  cmd->add_option("--width", opt->width, "Frame width, pixels")->capture_default_str();
  cmd->add_option("--height", opt->height, "Frame height, pixels")->capture_default_str();
  cmd->add_option("--columns", opt->columns, "Frames per row of strip.png")->capture_default_str();
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->callback([opt] {
    if (!(opt->period > 0)) Fail("caregiver: --period must be > 0, got ", opt->period);
    const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
    sim::SceneSpec scene;
    scene.seed = opt->seed;
    scene.camera.width = opt->width;
    scene.camera.height = opt->height;
    std::vector<std::string> ids = SplitList(opt->objects);
    if (std::find(ids.begin(), ids.end(), opt->object) == ids.end()) ids.push_back(opt->object);
    for (const std::string& id : ids) {
      sim::ObjectPlacement p;
      p.id = id;
      scene.objects.push_back(p);
    }
    auto world = sim::World::Create(scene, catalogue);
    caregiver::CaregiverConfig config;
    if (!opt->config.empty()) {
      YamlReader r(LoadYamlFile(opt->config), opt->config);
      config.Read(r);
    }
    config.teacher = caregiver::ParseTeacherProfile(opt->teacher);
    caregiver::Caregiver cg(*world, config);
    Rng rng = Rng::Stream(opt->seed, "caregiver_demo");
    TimeObserver unobserved;
    if (opt->behaviour != "present") {
      const auto o = cg.Present(opt->object, unobserved, rng);
      spdlog::info("{}", o.Describe());
      if (!o.success) Fail("caregiver: could not present ", opt->object, ": ", o.message);
    }

    const std::filesystem::path out(opt->out);
    EnsureDirectory(out / "frames");
    std::vector<cv::Mat> frames;
    std::vector<double> times;
    TimeObserver observer(opt->period, [&](double t) {
      const RgbdFrame f = world->Render(sim::kOverheadCamera);
      char name[32];
      std::snprintf(name, sizeof(name), "%04d.png", static_cast<int>(frames.size()));
      cv::imwrite((out / "frames" / name).string(), f.bgr);
      frames.push_back(f.bgr.clone());
      times.push_back(t);
    });
    observer.Tick(world->time());
    const auto t0 = std::chrono::steady_clock::now();
    caregiver::BehaviourOutcome o;
    if (opt->behaviour == "present") o = cg.Present(opt->object, observer, rng);
    else if (opt->behaviour == "show") o = cg.Show(opt->object, observer, rng);
    else o = cg.Manipulate(opt->object, observer, rng);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cv::imwrite((out / "strip.png").string(), ContactSheet(frames, times, opt->columns, 240));
    nlohmann::json j = caregiver::ToJson(o);
    j["teacher"] = opt->teacher;
    j["frames"] = frames.size();
    j["frame_period_s"] = opt->period;
    j["wall_s_with_rendering"] = wall;
    WriteFileAtomic(out / "outcome.json", j.dump(2) + "\n");
    spdlog::info("{}", o.Describe());
    spdlog::info("wrote {} frames, strip.png and outcome.json to {}", frames.size(), opt->out);
  });
}

}  // namespace macsi::apps
