// `macsi render`: builds a scene and writes one RGB-D frame from a camera.
#include <filesystem>
#include <sstream>

#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/apps/list_option.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/sim/world.h"

namespace macsi::apps {

void AddRenderCommand(CLI::App& app) {
  struct Options {
    std::string scene, objects, camera = "overhead", noise = "on", out;
    int width = 0, height = 0;
    uint64_t seed = 0;
    bool random_sides = false, mjcf = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("render", "Build a scene and write rgb.png, depth.png (16-bit mm), "
                                           "depth_vis.png and camera.json");
  auto* scene = cmd->add_option("--scene", opt->scene, "Scene YAML file")->check(CLI::ExistingFile);
  auto* objects = cmd->add_option("--objects", opt->objects,
                                  "Comma-separated object ids placed on the table (see `macsi catalogue`)");
  scene->excludes(objects);
  cmd->add_option("--camera", opt->camera, "overhead|head")->check(CLI::IsMember({"overhead", "head"}))->capture_default_str();
  cmd->add_option("--width", opt->width, "Image width in pixels (default: scene's, 640)");
  cmd->add_option("--height", opt->height, "Image height in pixels (default: scene's, 480)");
  cmd->add_option("--noise", opt->noise, "Kinect-like depth noise")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed for --objects placement and noise")->capture_default_str();
  cmd->add_flag("--random-sides", opt->random_sides, "With --objects: random resting sides");
  cmd->add_flag("--mjcf", opt->mjcf, "Also write the compiled scene as scene.xml");
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->callback([opt] {
    const sim::ObjectCatalogue cat = sim::LoadDefaultCatalogue();
    sim::SceneSpec spec;
    if (!opt->scene.empty()) {
      spec = sim::ReadSceneYaml(opt->scene);
    } else {
      const auto ids = SplitList(opt->objects);
      if (ids.empty()) Fail("render: give --scene FILE or --objects id,id,...");
      spec = sim::MakeTableScene(ids, cat, opt->seed, opt->random_sides);
    }
    sim::WorldConfig config;
    if (opt->camera == "overhead") {
      if (opt->width) spec.camera.width = opt->width;
      if (opt->height) spec.camera.height = opt->height;
    } else {
      if (opt->width) config.head_camera.width = opt->width;
      if (opt->height) config.head_camera.height = opt->height;
    }
    auto world = sim::World::Create(spec, cat, config);
    RgbdFrame frame = world->Render(opt->camera, opt->noise == "on");
    WriteRgbdFrame(opt->out, frame);
    WriteFileAtomic(std::filesystem::path(opt->out) / "scene.yaml", sim::SceneToYaml(spec));
    if (opt->mjcf) WriteFileAtomic(std::filesystem::path(opt->out) / "scene.xml", world->mjcf());
    spdlog::info("wrote {} ({}x{}, camera {}, noise {})", opt->out, frame.bgr.cols, frame.bgr.rows,
                 opt->camera, opt->noise);
  });
}

}  // namespace macsi::apps
