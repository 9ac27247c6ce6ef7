#pragma once
/// Experiment III-B distributed: its modules as processes over DDS, and the clients the
/// conductor (the process running the experiment loop) uses to drive them.
///
///   process     node          service          serves
///   sim         `sim`         macsi/sim        the world, the robot body and its action executor,
///                                              the caregiver (the "robot interface" machine; the
///                                              action and caregiver modules live here because
///                                              they act in its world)
///   perception  `perception`  macsi/perception still-scene segmentation, the appearance model
///   curiosity   `curiosity`   macsi/curiosity  SGIM-ACTS (or random) choice, competences
///   memory      `memory`      macsi/memory     the episodic memory (memory_service.h)
///   conductor   `conductor`   -                the experiment loop (RunCuriosityExperiment)
///
/// Step-synchronised: the conductor makes one call at a time in the loop's fixed order; each
/// module computes only when called, exactly what its in-process twin (curiosity_modules.h)
/// computes, so the distributed run's result.json equals the in-process run's but for wall time
/// and paths. The modules start empty and receive the run's config from the conductor ("init");
/// they answer with the resolved config, which the conductor checks against its own.
///
/// For observers and recordings (`macsi record`), the sim node also publishes every look on the
/// camera and proprioception topics (sensor_topics.h), the curiosity node its choices and
/// competences (curiosity/choice, curiosity/competence), and the conductor the step clock
/// (experiment/step_clock: begin and end of each step, simulated time); nothing depends on them.

#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "macsi/experiments/curiosity_modules.h"
#include "macsi/middleware/node.h"
#include "macsi/middleware/participant.h"

namespace macsi::experiments {

/// How a module process rebuilds the conductor's config: the experiment config file's text and
/// the command-line overrides the conductor applied.
struct CuriosityConfigSource {
  std::string yaml;     ///< text of the experiment config file; empty: the defaults
  std::string context;  ///< its path, for error messages
  /// Any of strategy, teacher, seed, steps, objects, evaldb, eval_every.
  nlohmann::json overrides = nlohmann::json::object();
};
/// The config the source describes (not yet resolved: see ResolveCuriosityConfig).
CuriosityExperimentConfig BuildCuriosityConfig(const CuriosityConfigSource& source);
nlohmann::json ToJson(const CuriosityConfigSource& source);
CuriosityConfigSource CuriosityConfigSourceFromJson(const nlohmann::json& j);

/// Node (participant) names of the module processes the conductor talks to.
struct CuriosityNodeNames {
  std::string sim = "sim", perception = "perception", curiosity = "curiosity", memory = "memory";
};

/// The conductor's side: clients of the module processes behind the loop's interfaces.
class DistributedModules {
 public:
  /// Waits up to wait_s for every module process, then initialises sim, perception and
  /// curiosity with the config. `check` (optional) is called before every call and may throw
  /// to stop the run (e.g. on a signal). Throws macsi::Error naming a module that does not come
  /// up, or whose resolved config differs from the conductor's.
  DistributedModules(middleware::Participant& participant, const CuriosityConfigSource& source,
                     const CuriosityNodeNames& names, double wait_s, std::function<void()> check = {});
  ~DistributedModules();
  CuriosityModules modules();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// `sim:`, `perception:`, `curiosity:` sections: no keys yet (the config comes from the
/// conductor). `conductor` is registered by the command line, which owns the evaluation.
int SimNodeMain(middleware::NodeContext& ctx);
int PerceptionNodeMain(middleware::NodeContext& ctx);
int CuriosityNodeMain(middleware::NodeContext& ctx);

/// Registers sim, perception, curiosity, and action and caregiver (which explain that the sim
/// node serves them).
void AddCuriosityNodes(middleware::NodeRegistry& registry);

}  // namespace macsi::experiments
