#pragma once
/// SGIM-ACTS (the paper's Section II-B and Appendix A) over generic tasks and strategies, and the
/// random baseline: the decision level of the curiosity study.
///
/// One decision step of an experiment:
///   Choice c = learner.Choose();                  // (task, strategy) and action parameters
///   ... act, recognise the object's view at post, compute gamma with Competence() ...
///   learner.Report(c.task, c.strategy, gamma);    // updates R(task, strategy) and its interest
/// The learner owns its random generators (derived from the Rng given at construction), so a
/// run is deterministic given that Rng, and SaveState()/LoadState() at a step boundary resume it
/// bit-identically.

#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "macsi/common/random.h"
#include "macsi/curiosity/curiosity_config.h"
#include "macsi/curiosity/parameter_space.h"

namespace macsi::curiosity {

/// Why a pair was chosen.
enum class ChoiceMode {
  kWarmup,        ///< SGIM-ACTS warm-up sweep: a pair with fewer than warmup_samples samples
  kGreedy,        ///< the pair of highest interest
  kProportional,  ///< drawn with probability proportional to interest
  kUniform,       ///< drawn uniformly among all pairs (SGIM-ACTS exploration share)
  kRandom,        ///< the random baseline
};

/// "warmup", "greedy", "proportional", "uniform", "random".
const char* ChoiceModeName(ChoiceMode mode);

/// One decision: the task (object) index, the strategy index, how it was chosen and the
/// parameters sampled in the strategy's parameter space (empty if the space is empty).
struct Choice {
  int task = 0;
  int strategy = 0;
  ChoiceMode mode = ChoiceMode::kUniform;
  ParameterSample parameters;
};

/// The interest of one pair, for logging.
struct PairInterest {
  int task = 0;
  int strategy = 0;
  /// N = |R(task, strategy)|.
  int samples = 0;
  /// false while N < kMinMeasuredSamples (then `interest` comes from the unmeasured rule).
  bool measured = false;
  /// interest(task, strategy) of Appendix A with the small-sample rule (see Interest()).
  double interest = 0.0;
};

class CuriosityLearner {
 public:
  /// `tasks` are the task (object) labels, unique and non-empty; the config is validated.
  /// Throws macsi::Error on a bad config or task list.
  CuriosityLearner(CuriosityConfig config, std::vector<std::string> tasks, Rng rng);

  /// The next (task, strategy) and its action parameters. Throws macsi::Error if the previous
  /// choice has not been reported yet.
  Choice Choose();

  /// Appends `competence` to R(task, strategy) and updates the interests (that pair's, and the
  /// unmeasured pairs' which depend on the measured ones). Must follow
  /// the Choose() that returned this (task, strategy); throws macsi::Error otherwise, or if
  /// the competence is not finite.
  void Report(int task, int strategy, double competence);

  int num_tasks() const { return static_cast<int>(tasks_.size()); }
  int num_strategies() const { return static_cast<int>(config_.strategies.size()); }
  const std::string& task_name(int task) const;
  const std::string& strategy_name(int strategy) const;
  /// Index of a task or strategy label; throws macsi::Error for an unknown label.
  int TaskIndex(std::string_view label) const;
  int StrategyIndex(std::string_view name) const;

  /// Number of completed steps (reports).
  int steps() const { return steps_; }
  /// The choice waiting for its Report(), if any.
  const std::optional<Choice>& pending() const { return pending_; }
  /// R(task, strategy): the competences reported for the pair, oldest first.
  std::span<const double> History(int task, int strategy) const;
  /// The lower-level episodes of the pair: parameters and the progress each produced.
  std::span<const ParameterEpisode> Episodes(int task, int strategy) const;
  /// interest(task, strategy) now: Interest() of the pair's history once it holds
  /// kMinMeasuredSamples competences, before that the value of config.unmeasured_interest.
  double Interest(int task, int strategy) const;
  /// All pairs, task-major (task 0 with every strategy, then task 1, ...).
  std::vector<PairInterest> Interests() const;
  /// {task label: {strategy name: interest}}, for per-step logs.
  nlohmann::json InterestMapJson() const;

  const CuriosityConfig& config() const { return config_; }
  const std::vector<std::string>& tasks() const { return tasks_; }

  /// The full mutable state (histories, episodes, pending choice, random generators) and, for
  /// checking, the config and task list.
  nlohmann::json StateToJson() const;
  /// Restores a state written by StateToJson(). Throws macsi::Error (prefixed by `context`) if
  /// it is malformed or was written with another config or task list; the learner is then left
  /// unchanged.
  void StateFromJson(const nlohmann::json& state, const std::string& context);
  void StateFromJson(const nlohmann::json& state);
  /// StateToJson() written atomically (macsi::WriteFileAtomic) to `path`.
  void SaveState(const std::filesystem::path& path) const;
  /// StateFromJson() of the file at `path`; the error names the file.
  void LoadState(const std::filesystem::path& path);

 private:
  size_t PairIndex(int task, int strategy) const;
  void CheckPair(int task, int strategy, const char* who) const;
  void UpdateInterests();
  int PickGreedy();
  int PickProportional();
  void ClearState();

  CuriosityConfig config_;
  std::vector<std::string> tasks_;
  // choice of pairs and sampling of parameters draw from separate streams, so that a change in
  // the lower level does not shift the higher level's choices
  Rng select_rng_;
  Rng parameter_rng_;
  int steps_ = 0;
  std::optional<Choice> pending_;
  // per pair, task-major
  std::vector<std::vector<double>> histories_;
  std::vector<std::vector<ParameterEpisode>> episodes_;
  // the Appendix A interest of each pair's history (0 while not measurable)
  std::vector<double> measured_interests_;
  // the interests used for choosing: measured_interests_, or the unmeasured rule's value
  std::vector<double> interests_;
};

}  // namespace macsi::curiosity
