#pragma once
/// The lower level of SGIM-ACTS (state-space exploration): within the strategy chosen for a task,
/// the action's parameters are sampled so that repeated episodes produce varied new views.
///
/// A strategy's parameter space is a list of named continuous parameters with ranges and named
/// discrete parameters with their values; the experiment defines the concrete spaces (push side
/// and stroke, drop height, which change to ask of the caregiver). Sampling is uniform, except
/// that a share of the samples is drawn near the parameters of past episodes of the same
/// (task, strategy) pair, chosen with probability proportional to the competence progress they
/// produced (see LocalExplorationConfig).

#include <map>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "macsi/common/random.h"

namespace macsi {
class YamlReader;
}

namespace macsi::curiosity {

/// A real parameter sampled in [min, max] (units are the experiment's, e.g. metres).
struct ContinuousParameter {
  std::string name;
  double min = 0.0;
  double max = 1.0;
};

/// A parameter taking one of a few named values (e.g. side: left, right).
struct DiscreteParameter {
  std::string name;
  std::vector<std::string> values;
};

/// The parameters of one strategy's actions. An empty space has nothing to sample.
struct ParameterSpace {
  std::vector<ContinuousParameter> continuous;
  std::vector<DiscreteParameter> discrete;

  bool empty() const { return continuous.empty() && discrete.empty(); }
  /// Whether a continuous or discrete parameter of that name is in the space.
  bool Has(const std::string& name) const;
  /// Throws macsi::Error (prefixed by `context`) on an empty or repeated name, a range that is
  /// not finite or has min > max, or a discrete parameter without values.
  void Validate(const std::string& context) const;
  /// Reads `continuous: [{name, min, max}]` and `discrete: [{name, values: [...]}]`; unknown keys
  /// are an error.
  void Read(YamlReader& reader);
};

/// One draw from a ParameterSpace: a value for every parameter of the space.
struct ParameterSample {
  std::map<std::string, double> continuous;
  std::map<std::string, std::string> discrete;

  /// The value of a continuous parameter; throws macsi::Error if the sample has no such name.
  double Continuous(const std::string& name) const;
  /// The value of a discrete parameter; throws macsi::Error if the sample has no such name.
  const std::string& Discrete(const std::string& name) const;

  friend bool operator==(const ParameterSample&, const ParameterSample&) = default;
};

nlohmann::json ToJson(const ParameterSample& sample);
/// Throws macsi::Error (prefixed by `context`) if `j` is not of the form written by ToJson.
ParameterSample ParameterSampleFromJson(const nlohmann::json& j,
                                        const std::string& context = "parameter sample");

/// How much of the parameter sampling exploits past progress.
struct LocalExplorationConfig {
  /// Share of the samples drawn near a past episode of the same pair (the rest is uniform over
  /// the space). Only used once some episode of the pair produced progress. In [0, 1].
  double share = 0.25;
  /// Standard deviation of the Gaussian perturbation of a continuous parameter, as a fraction of
  /// its range; the result is reflected back into [min, max]. >= 0.
  double perturbation = 0.1;
  /// Probability that a discrete parameter is redrawn uniformly instead of kept. In [0, 1].
  double discrete_resample = 0.2;

  void Validate(const std::string& context) const;
  void Read(YamlReader& reader);
};

/// A past episode of one (task, strategy) pair: its parameters and the competence progress it
/// produced, |gamma_t - gamma_(t-1)| within the pair's history (0 for the pair's first episode).
struct ParameterEpisode {
  ParameterSample parameters;
  double progress = 0.0;
};

/// A uniform draw: continuous parameters in declaration order, then discrete ones.
ParameterSample SampleUniform(const ParameterSpace& space, Rng& rng);

/// A draw near `centre`: each continuous value perturbed by a Gaussian of standard deviation
/// `perturbation * (max - min)` and reflected into [min, max]; each discrete value kept, or with
/// probability `discrete_resample` redrawn uniformly. Throws macsi::Error if `centre` does not
/// belong to `space`.
ParameterSample SampleNear(const ParameterSpace& space, const ParameterSample& centre,
                           const LocalExplorationConfig& config, Rng& rng);

/// The lower-level sampler: with probability `config.share`, and only if some past episode has
/// progress > 0, a past episode is chosen with probability proportional to its progress and
/// SampleNear() is applied to it; otherwise SampleUniform(). An empty space returns an empty
/// sample without drawing from `rng`.
ParameterSample SampleParameters(const ParameterSpace& space,
                                 std::span<const ParameterEpisode> past,
                                 const LocalExplorationConfig& config, Rng& rng);

}  // namespace macsi::curiosity
