#pragma once
/// Configuration of the curiosity module: competence constant, interest window, strategy costs
/// and parameter spaces, selection shares. Defaults and their reasons: macsi/curiosity/README.md.

#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "macsi/curiosity/interest.h"
#include "macsi/curiosity/parameter_space.h"

namespace macsi {
class YamlReader;
}

namespace macsi::curiosity {

/// A learning strategy sigma: its name, its cost kappa(sigma) and its actions' parameter space.
struct StrategySpec {
  std::string name;
  /// kappa(sigma) of Appendix A, > 0: the interest of a pair is divided by it.
  double cost = 1.0;
  ParameterSpace parameters;

  /// Reads `name` (required), `cost`, `parameters`; unknown keys are an error.
  void Read(YamlReader& reader);
};

/// The paper's three strategies with their default costs: robot push (1.0), robot
/// take-lift-throw (1.5: a longer chain with a grasp that may fail) and asking the caregiver to
/// manipulate or show the object (2.0: it spends the human's time). Empty parameter spaces: the
/// experiment defines them.
std::vector<StrategySpec> DefaultStrategies();

/// How (task, strategy) pairs are chosen.
enum class SelectionRule {
  kSgimActs,  ///< warm-up sweep, then greedy / interest-proportional / uniform mix
  kRandom,    ///< the baseline: task and strategy each drawn uniformly, interest ignored
};

/// "sgim" or "random".
const char* SelectionRuleName(SelectionRule rule);

/// The interest given to a pair whose progress is not measurable yet (fewer than
/// kMinMeasuredSamples competences), computed over the measured pairs (0 if there are none).
enum class UnmeasuredInterest {
  kMean,  ///< the mean interest of the measured pairs: an untried pair is expected to be average
  kMax,   ///< the highest interest of the measured pairs: optimism, untried pairs tie with the best
};

/// "mean" or "max".
const char* UnmeasuredInterestName(UnmeasuredInterest rule);

struct CuriosityConfig {
  SelectionRule selection = SelectionRule::kSgimActs;
  /// The constant c1 of the competence formula (Appendix A: -1).
  double c1 = -1.0;
  /// The sliding window delta of the interest formula: even, >= 2. The exact formula needs
  /// delta + 1 competences of a pair; with ~75 steps over 15 pairs a pair has about 5, hence 4.
  int window = 4;
  /// SGIM-ACTS starts with a sweep in which every pair is sampled this many times (in random
  /// order), since a pair without samples has no measured interest. >= 0.
  int warmup_samples = 1;
  /// Interest of the pairs with fewer than 2 competences (their progress is not measurable).
  UnmeasuredInterest unmeasured_interest = UnmeasuredInterest::kMean;
  /// How a history of 2..window competences is read (interest.h).
  SmallSampleRule small_sample = SmallSampleRule::kPad;
  /// After the warm-up, each choice is the pair of highest interest with this probability
  /// (ties broken uniformly), ...
  double greedy_share = 0.6;
  /// ... a pair drawn with probability proportional to its interest with this one (uniformly if
  /// all interests are 0), ...
  double proportional_share = 0.25;
  /// ... and a pair drawn uniformly with this one, so that every pair keeps being sampled with
  /// probability >= uniform_share / (tasks x strategies) at every step. The three sum to 1.
  double uniform_share = 0.15;
  /// The strategies, in the order of the learner's strategy indices; names unique.
  std::vector<StrategySpec> strategies = DefaultStrategies();
  /// Lower-level (state-space) exploration within a strategy.
  LocalExplorationConfig local_exploration;

  /// Throws macsi::Error, prefixed by `context` and naming the field, on an invalid value.
  void Validate(const std::string& context = "curiosity config") const;
  /// Reads the keys above (`selection: sgim|random`, `strategies: [{name, cost, parameters}]`,
  /// `local_exploration: {share, perturbation, discrete_resample}`); keys not given keep their
  /// defaults, a given `strategies` list replaces the default one, unknown keys are an error.
  void Read(YamlReader& reader);
};

/// The resolved config, for writing next to a run's results (and into saved states).
nlohmann::json ToJson(const CuriosityConfig& config);

}  // namespace macsi::curiosity
