#pragma once
/// Each `macsi` subcommand lives in its own file and registers itself here. A command's
/// callback throws macsi::Error on bad input; main() prints it as one line and exits 1.
/// `macsi bench <what>` subcommands register on the `bench` app passed to them.

#include <filesystem>

#include <CLI/CLI.hpp>
#include <nlohmann/json_fwd.hpp>

namespace macsi::experiments {
struct CuriosityExperimentConfig;
struct CuriosityModules;
}  // namespace macsi::experiments

namespace macsi::apps {

/// One run of experiment III-B scored on its evaluation database (recorded first when absent):
/// in-process when modules is null, else over the given modules (the distributed conductor,
/// node_command.cc, which logs each step instead of a progress bar). Defined in
/// experiment_command.cc.
nlohmann::json RunCuriosityWithEvaluation(experiments::CuriosityExperimentConfig config,
                                          const std::filesystem::path& out, bool resume, bool progress, bool plots,
                                          bool save_frames, const experiments::CuriosityModules* modules);

// Subcommands (one line each).
void AddExperimentCommand(CLI::App& app);
void AddExperimentPushCommand(CLI::App& experiment);  // `macsi experiment push`
void AddCatalogueCommand(CLI::App& app);
void AddRenderCommand(CLI::App& app);
void AddActCommand(CLI::App& app);
void AddCalibrateCommand(CLI::App& app);
void AddObjectsCommand(CLI::App& app);
void AddEvalDbCommand(CLI::App& app);
void AddCaregiverCommand(CLI::App& app);
void AddPerceiveCommand(CLI::App& app);
void AddNodeCommand(CLI::App& app);
void AddLaunchCommand(CLI::App& app);
void AddRecordCommand(CLI::App& app);

/// Benchmarks: each adds one subcommand to `macsi bench`.
void AddBenchSim(CLI::App& bench);
void AddBenchActions(CLI::App& bench);
void AddBenchAppearanceSim(CLI::App& bench);
void AddBenchAppearanceStability(CLI::App& bench);
void AddBenchCaregiver(CLI::App& bench);
void AddBenchPerceptionMotion(CLI::App& bench);
void AddBenchMiddleware(CLI::App& bench);
// (one line each)

}  // namespace macsi::apps
