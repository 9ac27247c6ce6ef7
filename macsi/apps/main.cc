// The macsi command line: one composition root per subcommand.
#include <malloc.h>

#include <cstdio>
#include <exception>

#include <spdlog/spdlog.h>

#include "macsi/apps/commands.h"
#include "macsi/common/error.h"

int main(int argc, char** argv) {
  // Keep freed heap in the process: returning it to the OS made long runs several times
  // slower in image processing loops.
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);
  mallopt(M_MMAP_THRESHOLD, 64 * 1024 * 1024);

  CLI::App app{
      "macsi: active object learning (MACSi architecture, SGIM-ACTS curiosity) on a simulated "
      "humanoid at a table with an RGB-D sensor"};
  app.require_subcommand(1);
  // one line per error, as for every other bad input
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return std::string("macsi: error: ") + e.what() + " (see --help)\n";
  });
  app.set_version_flag("--version", "macsi 0.1.0");
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|off")->capture_default_str();
  app.parse_complete_callback([&] { spdlog::set_level(spdlog::level::from_str(log_level)); });

  // Subcommands, one line each.
  macsi::apps::AddExperimentCommand(app);
  macsi::apps::AddExperimentPushCommand(*app.get_subcommand("experiment"));
  macsi::apps::AddCatalogueCommand(app);
  macsi::apps::AddRenderCommand(app);
  macsi::apps::AddActCommand(app);
  macsi::apps::AddCalibrateCommand(app);
  macsi::apps::AddObjectsCommand(app);
  macsi::apps::AddEvalDbCommand(app);
  macsi::apps::AddCaregiverCommand(app);
  macsi::apps::AddPerceiveCommand(app);
  macsi::apps::AddNodeCommand(app);
  macsi::apps::AddLaunchCommand(app);
  macsi::apps::AddRecordCommand(app);

  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that print their figures as JSON");
  bench->require_subcommand(1);
  // Benchmarks, one line each.
  macsi::apps::AddBenchSim(*bench);
  macsi::apps::AddBenchActions(*bench);
  macsi::apps::AddBenchAppearanceSim(*bench);
  macsi::apps::AddBenchAppearanceStability(*bench);
  macsi::apps::AddBenchCaregiver(*bench);
  macsi::apps::AddBenchPerceptionMotion(*bench);
  macsi::apps::AddBenchMiddleware(*bench);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const macsi::Error& e) {
    std::fprintf(stderr, "macsi: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "macsi: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
