#pragma once
/// Experiment III-B of Ivaldi et al. (2014): a robot learns to recognise objects by choosing, at
/// each decision step, an object and a strategy (push it, take-lift-throw it, or ask the
/// caregiver to show or manipulate it) with SGIM-ACTS curiosity or at random, with an unbiased
/// or a biased teacher, and is evaluated on a database of whole RGB-D images it never learns
/// from.
///
/// The loop drives its modules through the interfaces of curiosity_modules.h: the simulated
/// world with the robot body, its action executor and the caregiver; still-scene perception and
/// the appearance model; the curiosity learner; the episodic memory. In-process (the default)
/// they are the modules themselves; the distributed run passes clients of the module processes
/// (macsi/experiments/distributed/) and gets the same results. The only label the robot gets is the name of the
/// object it asked for. Runs are resumable: the state of every module is saved at each step
/// boundary, and a resumed run gives the same results as an uninterrupted one.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "macsi/action/executor.h"
#include "macsi/body/mujoco_body.h"
#include "macsi/caregiver/caregiver.h"
#include "macsi/curiosity/curiosity_config.h"
#include "macsi/experiments/still_scene.h"
#include "macsi/perception/appearance/appearance_config.h"
#include "macsi/perception/appearance/appearance_model.h"

namespace macsi::experiments {

struct CuriosityExperimentConfig {
  std::string strategy = "sgim";  ///< "sgim" (SGIM-ACTS) or "random"
  std::string teacher = "unbiased";  ///< "unbiased" or "biased"
  std::vector<std::string> objects = {"gray_dog", "violet_sphere", "red_bear", "yellow_car", "cubes"};
  int steps = 75;         ///< decision steps (the paper's runs: 59 and 74)
  uint64_t seed = 1;
  int eval_every = 5;     ///< steps between two evaluations (and one before the first step)
  /// The evaluation database folder; empty: <out>/evaldb, recorded when absent (by the
  /// composition root, see macsi/apps/experiment_command.cc).
  std::string evaldb;
  uint64_t evaldb_seed = 7;   ///< seed of the database when it is recorded
  int evaldb_images = 64;
  /// Simulated time left for the scene to come to rest after an action, s.
  double settle_s = 0.5;
  /// The robot's reach for acting: an object perceived outside this box (robot frame, m) is
  /// brought back by the caregiver before the robot acts on it.
  double reach_x_min = 0.22, reach_x_max = 0.48, reach_y_min = -0.24, reach_y_max = 0.24;
  curiosity::CuriosityConfig curiosity;  ///< selection follows `strategy`
  /// Which number of the recogniser's ranked views is p in the competence γ = n1·p1 + c1:
  /// "probability" (the view's share of the evidence, appearance::ViewMatch::probability) or
  /// "cosine" (its raw TF-IDF likelihood). With the cosine, γ scales with how many keypoints an
  /// object carries (p1 of a well-recognised cube ~0.03-0.08, of the sphere ~0.3-0.5), so the
  /// sphere, learnt from one view, looked as interesting as the cubes; with the probability a
  /// confidently recognised view gives p1 near 1 whatever the object, γ grows with the label's
  /// views n1, and an object whose images keep needing new views (the cubes) progresses most.
  /// Chosen on seeds 1001-1003 (docs/results/experiment_iiib.md).
  std::string competence_likelihood = "probability";
  /// What the competence takes when the recogniser's best view is under the appearance module's
  /// unknown likelihood (the answer "unknown"): "c1" (γ = c1, nothing was recognised) or
  /// "ranked" (the two best views all the same, as the recogniser ranks them).
  std::string competence_unknown = "c1";
  /// The appearance module's defaults but for recognition.new_view_likelihood, 0.07 instead of
  /// 0.25 (chosen on seeds >= 1000): another image of a toy on a side the robot has seen matches
  /// that view at about 0.08-0.15, so that at 0.25 nearly every image started a view of its own
  /// and the competence n1 p1 + c1 of every object kept growing with its number of views; at
  /// 0.07 the views of a learnt side absorb its images, the competence of a learnt object levels
  /// off, and the objects whose appearance keeps changing (the cubes) keep progressing.
  appearance::AppearanceConfig appearance = DefaultAppearance();
  StillSceneConfig still;
  caregiver::CaregiverConfig caregiver;  ///< the profile follows `teacher`
  action::ExecutorConfig action;
  body::MujocoBodyConfig body;

  /// The strategies' parameter spaces used when the config gives none: push side, stroke
  /// (0.04-0.12 m) and level (0.4-1.1: the hand pushes at that share of the object's perceived
  /// height, at least 0.04 m above the table; high, it can tip a standing object over), throw
  /// drop height (0.06-0.2 m) and release tilt (0-1.4 rad: the hand turns about its closing
  /// axis before letting go, and beyond about 1 rad the object lands on another side), which
  /// change to ask of the caregiver (show, manipulate). The throw's grasp yaw is no parameter:
  /// the pads close across the object's perceived long axis (GraspYawAcross in
  /// macsi/experiments/table_axis.h).
  static std::vector<curiosity::StrategySpec> DefaultStrategies();
  static appearance::AppearanceConfig DefaultAppearance();
  void Validate() const;
};

/// Reads a YAML file of the config (every key optional, unknown keys an error).
CuriosityExperimentConfig ReadCuriosityExperimentConfig(const std::filesystem::path& path);
/// The same from YAML text (a module process gets the file's text from the conductor) or a node;
/// context names the source in error messages.
CuriosityExperimentConfig ReadCuriosityExperimentConfigText(const std::string& yaml, const std::string& context);
CuriosityExperimentConfig ReadCuriosityExperimentConfig(const YAML::Node& node, const std::string& context);
nlohmann::json ToJson(const CuriosityExperimentConfig& config);

/// Scores the current model on held-out data the loop never learns from. Supplied by the
/// composition root from the evaluation code (macsi/experiments/evaluation), never by the loop.
/// Returns {"correct": int, "total": int, "f_measure": {label: value}, ...}.
using ModelEvaluator = std::function<nlohmann::json(const appearance::AppearanceModel& model)>;

struct CuriosityRunOptions {
  std::filesystem::path out;  ///< run folder: result.json, timeline.csv, report.md, state/
  ModelEvaluator evaluator;   ///< required
  bool resume = false;        ///< continue the run in `out` from its last completed step
  bool progress = true;       ///< progress bar on stderr
  bool plots = true;          ///< write the PNG figures at the end
  bool save_frames = false;   ///< write the pre/post frames with perception drawn to frames/
  bool log_steps = false;     ///< one log line per step (for runs logging to a file)
};

/// The robot's hand positions at its rest posture (robot frame), as its body senses them.
std::vector<Vec3> HomeHandPositions(const body::MujocoBodyConfig& config);

/// Runs (or resumes) one run; returns the summary object of result.json. Throws macsi::Error on
/// bad input (config, missing or corrupt files).
nlohmann::json RunCuriosityExperiment(const CuriosityExperimentConfig& config, const CuriosityRunOptions& options);

struct CuriosityModules;
/// The same run over modules wired elsewhere (curiosity_modules.h): the distributed run passes
/// clients of the module processes. The in-process overload above passes the Local* modules.
nlohmann::json RunCuriosityExperiment(const CuriosityExperimentConfig& config, const CuriosityRunOptions& options,
                                      const CuriosityModules& modules);

}  // namespace macsi::experiments
