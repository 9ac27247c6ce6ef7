#pragma once
/// The files of an experiment run folder: the resumable state saved at step boundaries and the
/// results (result.json, timeline.csv, report.md, figures).
///
/// State is written as a new generation folder state/<n>/ whose files are complete before
/// state.json (written atomically) points at it; the previous generation is removed afterwards.
/// A run killed at any moment leaves either the old or the new state, never a mix.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace macsi::experiments {

class RunFiles {
 public:
  explicit RunFiles(std::filesystem::path dir) : dir_(std::move(dir)) {}

  struct State {
    std::string world;       ///< sim::World::SaveState()
    std::string appearance;  ///< AppearanceModel::Serialize()
    nlohmann::json curiosity;  ///< CuriosityLearner::StateToJson()
    std::string caregiver;   ///< Caregiver::SaveState()
    nlohmann::json loop;     ///< the loop's own variables and log
  };

  bool HasState() const;
  /// Throws macsi::Error naming the file when the state is missing or corrupt.
  State LoadState() const;
  void SaveState(const State& state);

  /// Writes result.json (steps, evaluations, summary, resolved config), timeline.csv and
  /// report.md; returns the summary.
  nlohmann::json WriteResults(const nlohmann::json& config, const nlohmann::json& steps,
                              const nlohmann::json& evaluations, double wall_s,
                              const std::vector<std::string>& objects) const;
  /// Renders the figures of the run (Debian's /usr/bin/python3 with matplotlib); logs and
  /// continues when plotting is unavailable.
  void WritePlots() const;

  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

/// The summary of a run from its log: final_correct, share_per_object, share_per_action, ...
nlohmann::json SummariseRun(const nlohmann::json& config, const nlohmann::json& steps,
                            const nlohmann::json& evaluations, double wall_s, const std::vector<std::string>& objects);

/// Runs a plotting script of macsi/experiments/plots with arguments; returns false (and logs) if
/// it cannot run.
bool RunPlotScript(const std::string& script, const std::vector<std::string>& args);

}  // namespace macsi::experiments
