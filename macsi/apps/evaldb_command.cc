// `macsi evaldb`: records the evaluation database of experiment III-B (paper Appendix B): the
// caregiver puts the objects on the table one at a time in varied sides, headings and places and
// the overhead sensor takes one whole RGB-D frame of each. Layout: macsi/caregiver/evaluation_database.h.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <sstream>

#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/apps/list_option.h"
#include "macsi/caregiver/evaluation_database.h"
#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::apps {

void AddEvalDbCommand(CLI::App& app) {
  struct Options {
    std::string objects = "gray_dog,violet_sphere,red_bear,yellow_car,cubes";
    int images = 64;
    uint64_t seed = 1;
    int width = 640, height = 480;
    std::string noise = "on", config, out;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("evaldb", "Record the evaluation database: the caregiver places the objects in "
                                           "varied poses and the overhead sensor takes one frame of each");
  cmd->add_option("--objects", opt->objects, "Comma-separated object ids")->capture_default_str();
  cmd->add_option("--images", opt->images, "Number of images")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Seed: the same seed gives the same database")->capture_default_str();
  cmd->add_option("--width", opt->width, "Image width, pixels")->capture_default_str();
  cmd->add_option("--height", opt->height, "Image height, pixels")->capture_default_str();
  cmd->add_option("--noise", opt->noise, "Kinect-like depth noise")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  cmd->add_option("--caregiver-config", opt->config, "Caregiver YAML (keys of CaregiverConfig)")->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->callback([opt] {
    caregiver::EvaluationDatabaseConfig config;
    config.objects = SplitList(opt->objects);
    config.images = opt->images;
    config.seed = opt->seed;
    config.camera.width = opt->width;
    config.camera.height = opt->height;
    config.camera.noise = opt->noise == "on";
    if (!opt->config.empty()) {
      YamlReader r(LoadYamlFile(opt->config), opt->config);
      config.caregiver.Read(r);
    }
    const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
    const bool tty = isatty(fileno(stderr));
    const auto t0 = std::chrono::steady_clock::now();
    const auto summary = caregiver::RecordEvaluationDatabase(
        config, catalogue, opt->out,
        [&](int done, int total, const caregiver::EvaluationImage& image, const sim::World&) {
          const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          const int width = 30, filled = width * done / total;
          const std::string bar = std::string(filled, '#') + std::string(width - filled, '.');
          std::fprintf(stderr, "%s[%s] %3d/%d  %s  %-14s %-14s %5.1f s%s", tty ? "\r" : "", bar.c_str(), done, total,
                       image.image.c_str(), image.object.c_str(), image.placement.side.c_str(), s,
                       tty && done < total ? "" : "\n");
          std::fflush(stderr);
        });
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::string counts;
    for (const auto& [id, n] : summary.per_object) counts += " " + id + "=" + std::to_string(n);
    spdlog::info("evaldb: wrote {} images to {} in {:.1f} s ({:.0f} s simulated);{}", summary.images.size(), opt->out,
                 wall, summary.simulated_s, counts);
  });
}

}  // namespace macsi::apps
