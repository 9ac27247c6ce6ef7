// `macsi experiment curiosity`: experiment III-B (SGIM-ACTS vs random, unbiased vs biased
// teacher), one run or the 2x2 design over many seeds in parallel worker processes. This is the
// composition root that hands the loop its evaluator (the evaluation database scorer).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/apps/count_option.h"
#include "macsi/apps/list_option.h"
#include "macsi/caregiver/evaluation_database.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/experiments/design.h"
#include "macsi/experiments/evaluation/evaluation_set.h"
#include "macsi/experiments/parallel.h"
#include "macsi/sim/catalogue.h"

namespace macsi::apps {

namespace fs = std::filesystem;

namespace {

// Checks a config before any work is done (the evaluation database takes a while to record):
// its values, and that every object is in the catalogue.
void CheckConfig(const experiments::CuriosityExperimentConfig& c) {
  c.Validate();
  const sim::ObjectCatalogue catalogue = sim::LoadDefaultCatalogue();
  for (const std::string& id : c.objects) catalogue.Get(id);  // an unknown id fails here
}

// Records the evaluation database into dir unless it is there already.
void EnsureEvaluationDatabase(const fs::path& dir, const experiments::CuriosityExperimentConfig& c) {
  if (fs::exists(dir / "labels.json")) return;
  spdlog::info("recording the evaluation database: {} images of {} objects, seed {}, into {}", c.evaldb_images,
               c.objects.size(), c.evaldb_seed, dir.string());
  caregiver::EvaluationDatabaseConfig db;
  db.objects = c.objects;
  db.images = c.evaldb_images;
  db.seed = c.evaldb_seed;
  caregiver::RecordEvaluationDatabase(db, sim::LoadDefaultCatalogue(), dir);
}

}  // namespace

nlohmann::json RunCuriosityWithEvaluation(experiments::CuriosityExperimentConfig config, const fs::path& out,
                                          bool resume, bool progress, bool plots, bool save_frames,
                                          const experiments::CuriosityModules* modules) {
  const fs::path evaldb = config.evaldb.empty() ? out / "evaldb" : fs::path(config.evaldb);
  EnsureEvaluationDatabase(evaldb, config);
  config.evaldb = evaldb.string();
  const appearance::AppearanceModel extractor(config.appearance);
  const experiments::EvaluationSet set(evaldb, extractor, config.still, experiments::HomeHandPositions(config.body));
  if (set.images_without_object() > 0)
    spdlog::warn("evaluation database: no object entity found in {} of {} images", set.images_without_object(),
                 set.size());
  experiments::CuriosityRunOptions options;
  options.out = out;
  options.resume = resume;
  options.progress = progress;
  options.plots = plots;
  options.save_frames = save_frames;
  options.log_steps = modules != nullptr;
  const std::vector<std::string> objects = config.objects;
  options.evaluator = [&set, objects](const appearance::AppearanceModel& model) {
    return experiments::EvaluationJson(set.Evaluate(model), objects);
  };
  return modules ? experiments::RunCuriosityExperiment(config, options, *modules)
                 : experiments::RunCuriosityExperiment(config, options);
}

void AddExperimentCommand(CLI::App& app) {
  auto* exp = app.add_subcommand("experiment", "Run the paper's experiments");
  exp->require_subcommand(1);

  struct Options {
    std::string strategy = "sgim", teacher = "unbiased", objects, config, out, resume, evaldb;
    int steps = 0, seeds = 10, jobs = 0, first_seed = 1;
    uint64_t seed = 1;
    bool all_conditions = false, no_plots = false, quiet = false, save_frames = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cur = exp->add_subcommand(
      "curiosity", "Experiment III-B: curiosity-driven (SGIM-ACTS) or random choice of object and strategy, "
                   "with an unbiased or biased teacher; evaluated on a 64-image database");
  cur->add_option("--strategy", opt->strategy, "sgim|random")->check(CLI::IsMember({"sgim", "random"}))->capture_default_str();
  cur->add_option("--teacher", opt->teacher, "unbiased|biased")->check(CLI::IsMember({"unbiased", "biased"}))->capture_default_str();
  cur->add_option("--objects", opt->objects, "Comma-separated object ids (default: the paper's five)");
  cur->add_option("--steps", opt->steps, "Decision steps (default 75)")->check(AtLeast(1));
  cur->add_option("--seed", opt->seed, "Seed of the run")->capture_default_str();
  cur->add_option("--config", opt->config, "YAML file of the experiment config (flags override it)")->check(CLI::ExistingFile);
  cur->add_option("--evaldb", opt->evaldb, "Evaluation database folder (default: OUT/evaldb, recorded if absent)");
  cur->add_flag("--all-conditions", opt->all_conditions, "Run the 2x2 design (sgim|random x unbiased|biased) over --seeds seeds");
  cur->add_option("--seeds", opt->seeds, "With --all-conditions: seeds per condition")->check(AtLeast(1))->capture_default_str();
  cur->add_option("--first-seed", opt->first_seed, "With --all-conditions: the first seed")->check(AtLeast(0))->capture_default_str();
  cur->add_option("--jobs", opt->jobs, "With --all-conditions: worker processes (default: one per core)")->check(AtLeast(0));
  cur->add_option("--out", opt->out, "Output folder");
  cur->add_option("--resume", opt->resume, "Continue the run (or design) in this folder from its last completed step");
  cur->add_flag("--no-plots", opt->no_plots, "Do not render the PNG figures");
  cur->add_flag("--quiet", opt->quiet, "No progress bar");
  cur->add_flag("--save-frames", opt->save_frames, "Write each step's pre/post frames with perception drawn to OUT/frames/");
  cur->callback([opt] {
    const bool resume = !opt->resume.empty();
    if (resume && !opt->out.empty() && opt->out != opt->resume) Fail("give either --out or --resume, not both");
    const fs::path out = resume ? fs::path(opt->resume) : fs::path(opt->out);
    if (out.empty()) Fail("experiment curiosity: --out DIR is required");
    experiments::CuriosityExperimentConfig config;
    config.curiosity.strategies = experiments::CuriosityExperimentConfig::DefaultStrategies();
    if (!opt->config.empty()) config = experiments::ReadCuriosityExperimentConfig(opt->config);
    if (!opt->objects.empty()) config.objects = SplitList(opt->objects);
    if (opt->steps > 0) config.steps = opt->steps;
    if (!opt->evaldb.empty()) config.evaldb = opt->evaldb;
    if (!opt->all_conditions) {
      config.strategy = opt->strategy;
      config.teacher = opt->teacher;
      config.seed = opt->seed;
      CheckConfig(config);
      if (resume && !fs::exists(out / "state.json"))
        Fail("nothing to resume in ", out.string(), ": no run there (state.json); give --out to start one");
      const nlohmann::json summary =
          RunCuriosityWithEvaluation(config, out, resume, !opt->quiet, !opt->no_plots, opt->save_frames, nullptr);
      std::printf("%s\n", summary.dump(2).c_str());
      return;
    }
    CheckConfig(config);
    if (resume && (!fs::is_directory(out) || fs::is_empty(out)))
      Fail("nothing to resume in ", out.string(), ": no design there; give --out to start one");
    experiments::DesignOptions d;
    d.out = out;
    d.seeds = opt->seeds;
    d.first_seed = opt->first_seed;
    d.jobs = opt->jobs;
    d.resume = resume;
    d.plots = !opt->no_plots;
    if (!opt->config.empty()) d.worker_args.insert(d.worker_args.end(), {"--config", opt->config});
    if (!opt->objects.empty()) d.worker_args.insert(d.worker_args.end(), {"--objects", opt->objects});
    if (opt->steps > 0) d.worker_args.insert(d.worker_args.end(), {"--steps", std::to_string(opt->steps)});
    if (config.evaldb.empty()) config.evaldb = (out / "evaldb").string();
    EnsureEvaluationDatabase(config.evaldb, config);
    const nlohmann::json summary = experiments::RunCuriosityDesign(config, d);
    std::printf("%s\n", summary.dump(2).c_str());
  });
}

}  // namespace macsi::apps
