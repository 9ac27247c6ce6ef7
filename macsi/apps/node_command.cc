// `macsi node <name> [--config FILE] [--name INSTANCE]`: one module as one process over DDS.
// The composition root of the distributed run: each module's node function is registered here,
// and the conductor, which runs experiment III-B's loop over the module processes.
#include <cstdlib>

#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/experiments/distributed/curiosity_nodes.h"
#include "macsi/middleware/node.h"

namespace macsi::apps {

namespace {

// `conductor:` section: out (run folder, required), experiment (config file), the overrides
// strategy, teacher, seed, steps, objects, evaldb, eval_every; resume, plots, save_frames;
// wait_s (for the module processes to come up); modules: {sim, perception, curiosity, memory}
// (their node names). Paths are relative to the config file.
int ConductorNodeMain(middleware::NodeContext& ctx) {
  YamlReader r = ctx.Section("conductor");
  std::string out, experiment, evaldb;
  bool resume = false, plots = true, save_frames = false;
  double wait_s = 60;
  experiments::CuriosityConfigSource source;
  r.Read("out", &out);
  r.Read("experiment", &experiment);
  const auto override_key = [&](const char* key, auto value) {
    if (r.Read(key, &value)) source.overrides[key] = value;
  };
  override_key("strategy", std::string());
  override_key("teacher", std::string());
  override_key("seed", uint64_t{0});
  override_key("steps", 0);
  override_key("eval_every", 0);
  override_key("objects", std::vector<std::string>());
  r.Read("evaldb", &evaldb);
  r.Read("resume", &resume);
  r.Read("plots", &plots);
  r.Read("save_frames", &save_frames);
  r.Read("wait_s", &wait_s);
  experiments::CuriosityNodeNames names;
  r.Section("modules", [&](YamlReader& m) {
    m.Read("sim", &names.sim);
    m.Read("perception", &names.perception);
    m.Read("curiosity", &names.curiosity);
    m.Read("memory", &names.memory);
    m.Finish();
  });
  r.Finish();
  if (out.empty()) Fail(r.context(), ": out (the run folder) is required");
  if (!experiment.empty()) {
    source.context = ctx.Resolve(experiment).string();
    source.yaml = ReadFile(ctx.Resolve(experiment));
  }
  if (!evaldb.empty()) source.overrides["evaldb"] = ctx.Resolve(evaldb).string();
  const experiments::CuriosityExperimentConfig config = experiments::BuildCuriosityConfig(source);

  // a signal, or the death of a module the node requires, stops the run at the next call
  const auto check = [&ctx] {
    if (ctx.Sleep(0)) return;  // takes a pending signal
    if (ctx.exit_status() == 3) Fail("a module the conductor requires is gone (see above)");
    Fail("stopped by a signal");
  };
  try {
    experiments::DistributedModules modules(ctx.participant(), source, names, wait_s, check);
    const experiments::CuriosityModules m = modules.modules();
    const nlohmann::json summary =
        RunCuriosityWithEvaluation(config, ctx.Resolve(out), resume, false, plots, save_frames, &m);
    spdlog::info("conductor: run complete in {}: {}", ctx.Resolve(out).string(), summary.dump());
    return 0;
  } catch (const Error& e) {
    // the run folder keeps the last completed step: `resume: true` continues it
    spdlog::error("conductor: {}; the run stopped (resume it with resume: true)", e.what());
    if (ctx.stop_requested() && ctx.exit_status() == 0) return 0;
    return 3;
  }
}

middleware::NodeRegistry Nodes() {
  middleware::NodeRegistry registry;
  middleware::AddMiddlewareNodes(registry);          // memory, memory_probe
  experiments::AddCuriosityNodes(registry);          // sim (with action, caregiver), perception, curiosity
  registry.Add("conductor", "runs experiment III-B's loop over the module processes (step by step)",
               ConductorNodeMain);
  return registry;
}

}  // namespace

void AddNodeCommand(CLI::App& app) {
  struct Options {
    std::string type, config, name;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "node", "Run one module as a process over DDS (" + Nodes().Describe() +
                  "; action and caregiver are served by the sim process); stops on SIGINT/SIGTERM");
  cmd->add_option("type", o->type, "Node to run: " + Nodes().Describe())->required();
  cmd->add_option("--config", o->config, "YAML with middleware:, node: and the node's own section");
  cmd->add_option("--name", o->name, "Instance name peers report (default: the node type)");
  cmd->callback([o] {
    const middleware::NodeRegistry registry = Nodes();
    const int status = middleware::RunNode(o->type, registry.Get(o->type), o->config, o->name);
    if (status != 0) std::exit(status);
  });
}

}  // namespace macsi::apps
