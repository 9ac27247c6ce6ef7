// `macsi launch FILE.yaml`: an experiment's nodes as processes on this machine (see
// macsi/middleware/launch.h for the file format), one log per process, clean stop on SIGINT/SIGTERM.
#include <cstdlib>

#include "macsi/apps/commands.h"
#include "macsi/middleware/launch.h"

namespace macsi::apps {

void AddLaunchCommand(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("launch", "Start the processes of a launch file and stop them cleanly");
  cmd->add_option("file", *file, "Launch file (YAML)")->required()->check(CLI::ExistingFile);
  cmd->callback([file] {
    middleware::StopSignals stop;  // before any child or thread
    middleware::Launcher launcher(middleware::ReadLaunchFile(*file));
    const int status = launcher.Run(stop);
    if (status != 0) std::exit(status);
  });
}

}  // namespace macsi::apps
