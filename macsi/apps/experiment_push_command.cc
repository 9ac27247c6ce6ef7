// `macsi experiment push`: experiment III-A, the push-left study (every object pushed N times,
// displacement and view changes measured by the robot's perception, rolling classes). This is
// the composition root that hands the loop its validation probe (the true visible-surface
// centroid, from the evaluation code).
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "macsi/apps/commands.h"
#include "macsi/apps/count_option.h"
#include "macsi/apps/list_option.h"
#include "macsi/common/error.h"
#include "macsi/experiments/evaluation/push_validation.h"
#include "macsi/experiments/push_experiment.h"

namespace macsi::apps {

namespace fs = std::filesystem;

void AddExperimentPushCommand(CLI::App& experiment) {
  struct Options {
    std::string objects = "all", config, out;
    int trials = 0, jobs = 0;
    uint64_t seed = 1;
    bool save_frames = false, resume = false, no_plots = false, quiet = false, worker = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = experiment.add_subcommand(
      "push", "Experiment III-A: the push-left study (each object pushed --trials times; displacement, view "
              "changes, views and rolling class measured by the robot's perception; the class also by push "
              "direction against the object's perceived long axis)");
  auto* objects = cmd->add_option("--objects", opt->objects, "all, or comma-separated object ids")->capture_default_str();
  auto* trials = cmd->add_option("--trials", opt->trials, "Pushes per object (default 30)")->check(AtLeast(1));
  auto* seed = cmd->add_option("--seed", opt->seed, "Seed of the study")->capture_default_str();
  cmd->add_option("--jobs", opt->jobs, "Worker processes, one object each at a time (default: one per core; 1: "
                                       "everything in this process)")
      ->check(AtLeast(0));
  cmd->add_option("--config", opt->config, "YAML file of the study's config (flags override it)")->check(CLI::ExistingFile);
  cmd->add_option("--out", opt->out, "Output folder")->required();
  cmd->add_flag("--resume", opt->resume, "Continue the study in --out, keeping the trials done");
  cmd->add_flag("--no-plots", opt->no_plots, "Do not render the PNG figures");
  cmd->add_flag("--quiet", opt->quiet, "No progress bar");
  cmd->add_flag("--save-frames", opt->save_frames, "Write each push's pre/post frames with perception drawn to OUT/objects/<id>/frames/");
  cmd->add_flag("--worker", opt->worker, "(internal) run the listed objects of the study in --out, as a worker process")
      ->group("");
  cmd->callback([opt, objects, trials, seed] {
    experiments::PushExperimentConfig config;
    if (!opt->config.empty()) config = experiments::ReadPushExperimentConfig(opt->config);
    if (objects->count() > 0 || opt->config.empty()) {
      config.objects.clear();  // empty: the whole catalogue
      if (opt->objects != "all") {
        config.objects = SplitList(opt->objects);
        if (config.objects.empty()) Fail("experiment push: --objects lists no object");
      }
    }
    if (trials->count() > 0) config.trials = opt->trials;
    if (seed->count() > 0 || opt->config.empty()) config.seed = opt->seed;
    const experiments::TruthProbe probe = experiments::TrueLookOf;
    if (opt->worker) {
      for (const std::string& id : config.objects) experiments::RunPushWorker(config, id, opt->out, probe, opt->save_frames);
      return;
    }
    if (opt->resume && !std::filesystem::exists(std::filesystem::path(opt->out) / "study.json"))
      Fail("nothing to resume in ", opt->out, ": no study there (study.json); run without --resume to start one");
    experiments::PushRunOptions options;
    options.out = opt->out;
    options.truth = probe;
    options.resume = opt->resume;
    options.progress = !opt->quiet;
    options.plots = !opt->no_plots;
    options.jobs = opt->jobs;
    options.save_frames = opt->save_frames;
    if (!opt->config.empty()) options.worker_args.insert(options.worker_args.end(), {"--config", opt->config});
    if (trials->count() > 0) options.worker_args.insert(options.worker_args.end(), {"--trials", std::to_string(opt->trials)});
    if (seed->count() > 0) options.worker_args.insert(options.worker_args.end(), {"--seed", std::to_string(opt->seed)});
    const nlohmann::json result = experiments::RunPushExperiment(config, options);
    nlohmann::json brief = nlohmann::json::object();
    for (const auto& [id, s] : result["objects"].items())
      brief[id] = {{"median_dy", s["median_dy"]}, {"view_change_rate", s["view_change_rate"]},
                   {"n_views", s["n_views"]}, {"rolling_class", s["rolling_class"]}};
    std::printf("%s\n", nlohmann::json({{"objects", brief}, {"pushes", result["pushes"]}, {"wall_s", result["wall_s"]},
                                        {"out", opt->out}}).dump(2).c_str());
  });
}

}  // namespace macsi::apps
