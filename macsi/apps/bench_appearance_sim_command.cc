// `macsi bench appearance-sim`: the appearance module on rendered objects. Each object alone on
// the table at random places, headings and resting sides (depth noise on), cut out by the
// robot's still-scene perception; learned from --train views per object, one object at a time,
// then recognised on --test new views. Prints the benchmark's JSON (accuracy, macro F1, per
// object F1, times, dictionary figures).
// `macsi bench appearance-stability`: how well a view just learned matches the same object
// slid, turned or on another side (experiments::MeasureViewStability).
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/apps/list_option.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/experiments/progress.h"
#include "macsi/experiments/rendered_views.h"
#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/sim/catalogue.h"

namespace macsi::apps {

void AddBenchAppearanceSim(CLI::App& bench) {
  struct Options {
    std::string catalogue = "toys", objects, out;
    experiments::RenderedViewsConfig views;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "appearance-sim", "Appearance learning and recognition on rendered views of catalogue objects (perceived masks)");
  cmd->add_option("--catalogue", opt->catalogue, "toys (the paper's objects) or ycb (../shared/data/ycb)")
      ->check(CLI::IsMember({"toys", "ycb"}))
      ->capture_default_str();
  cmd->add_option("--objects", opt->objects,
                  "Comma-separated ids (default: the five of experiment III-B for toys, every YCB object for ycb)");
  cmd->add_option("--train", opt->views.train, "Views per object to learn from")->capture_default_str();
  cmd->add_option("--test", opt->views.test, "New views per object to recognise")->capture_default_str();
  cmd->add_option("--seed", opt->views.seed, "Seed of the poses")->capture_default_str();
  cmd->add_option("--out", opt->out, "Also write the JSON to this file");
  cmd->callback([opt] {
    sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
    std::vector<std::string> ids = sim::ExperimentIIIBObjects();
    if (opt->catalogue == "ycb") {
      const auto dir = sim::DefaultSharedDataDir() / "ycb";
      if (!std::filesystem::exists(dir)) Fail("bench appearance-sim: no YCB data at ", dir.string(), " (set MACSI_SHARED_DATA)");
      sim::ObjectCatalogue ycb = sim::ObjectCatalogue::LoadYcb(dir);
      ids = ycb.ids();
      catalogue.Merge(ycb);
    }
    if (!opt->objects.empty()) ids = SplitList(opt->objects);
    for (const auto& id : ids) catalogue.Get(id);  // unknown ids fail before any rendering
    spdlog::info("rendering {} + {} views of {} objects", opt->views.train, opt->views.test, ids.size());
    const experiments::RenderedViews views = experiments::RenderObjectViews(
        catalogue, ids, opt->views, experiments::HomeHandPositions(body::MujocoBodyConfig{}));
    const appearance::BenchResult r =
        appearance::RunBench(views.samples, ids, appearance::AppearanceConfig{});
    nlohmann::json j = appearance::BenchResultToJson(r);
    j["catalogue"] = opt->catalogue;
    j["objects"] = ids;
    j["train_views_per_object"] = opt->views.train;
    j["test_views_per_object"] = opt->views.test;
    j["seed"] = opt->views.seed;
    j["renders_without_object"] = views.redrawn;
    const std::string text = j.dump(2);
    if (!opt->out.empty()) WriteFileAtomic(opt->out, text + "\n");
    std::printf("%s\n", text.c_str());
  });
}

void AddBenchAppearanceStability(CLI::App& bench) {
  struct Options {
    std::string objects, out, config;
    bool quiet = false;
    experiments::ViewStabilityConfig stability;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = bench.add_subcommand(
      "appearance-stability",
      "Likelihood of a just-learned view after the object is rendered again, slid, turned or laid on another side");
  cmd->add_option("--objects", opt->objects,
                  "Comma-separated toy ids (default: the five of experiment III-B)");
  cmd->add_option("--bases", opt->stability.bases, "Base poses per object")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", opt->stability.seed, "Seed of the poses and the depth noise")->capture_default_str();
  cmd->add_option("--config", opt->config, "Appearance config YAML (default: the module's defaults)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Also write the JSON to this file");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  cmd->footer(
      "Each base pose (random place, heading, resting side) is learned as the only view of a fresh "
      "appearance model (default configuration, or --config) and recognised after each change: 'again' "
      "(same pose, new depth noise), moved by 5, 20 and 80 mm, turned by 5, 15, 30 and 90 degrees, and "
      "every other resting side. Prints per change the likelihood's quartiles and the share at or above "
      "the new-view thresholds 0.07 (III-B), 0.10 (III-A) and 0.25 (the default), and the median per "
      "object and per resting side of the base pose (per_object, per_side).");
  cmd->callback([opt] {
    const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
    const std::vector<std::string> ids = opt->objects.empty() ? sim::ExperimentIIIBObjects() : SplitList(opt->objects);
    const appearance::AppearanceConfig config =
        opt->config.empty() ? appearance::AppearanceConfig{} : appearance::LoadAppearanceConfig(opt->config);
    experiments::Progress progress("base poses", opt->stability.bases * static_cast<int>(ids.size()), !opt->quiet);
    const nlohmann::json j = experiments::MeasureViewStability(
        catalogue, ids, opt->stability, experiments::HomeHandPositions(body::MujocoBodyConfig{}), config,
        [&](int done) { progress.Update(done); });
    progress.Finish();
    const std::string text = j.dump(2);
    if (!opt->out.empty()) WriteFileAtomic(opt->out, text + "\n");
    std::printf("%s\n", text.c_str());
  });
}

}  // namespace macsi::apps
