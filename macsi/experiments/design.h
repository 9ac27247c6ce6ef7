#pragma once
/// The 2x2 design of experiment III-B (SGIM-ACTS | random) x (unbiased | biased teacher) over many
/// seeds: each run is a worker process of this executable (`macsi experiment curiosity ...`),
/// runs share the evaluation database, and the results are aggregated per condition (mean with
/// 95 % interval over seeds) and as seed-paired differences.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "macsi/experiments/curiosity_experiment.h"

namespace macsi::experiments {

struct DesignOptions {
  std::filesystem::path out;  ///< DIR/<strategy>_<teacher>/seed_<n>/, DIR/design.json, DIR/report.md
  int seeds = 10;
  int first_seed = 1;
  int jobs = 0;          ///< worker processes; 0 = one per core
  bool resume = false;   ///< finish unfinished runs, keep finished ones
  bool plots = true;
  /// Arguments given to every worker besides strategy, teacher, seed, out (e.g. --config FILE,
  /// --steps N, --objects ...).
  std::vector<std::string> worker_args;
};

/// Runs the design and writes its aggregate; returns design.json's content.
nlohmann::json RunCuriosityDesign(const CuriosityExperimentConfig& config, const DesignOptions& options);

/// Aggregates the finished runs under dir (any subset of the design) into design.json and
/// report.md; returns the aggregate.
nlohmann::json AggregateCuriosityDesign(const std::filesystem::path& dir);

/// Mean and half-width of the 95 % confidence interval (Student's t) of values.
std::pair<double, double> MeanCi95(const std::vector<double>& values);

}  // namespace macsi::experiments
