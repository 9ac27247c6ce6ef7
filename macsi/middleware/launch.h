#pragma once
/// `macsi launch FILE.yaml`: starts an experiment's nodes as processes on this machine, one
/// log file per process, and stops them cleanly.
///
/// Launch file (every key but processes optional; unknown keys are errors):
///   domain_id: 42          # given to every process as MACSI_DOMAIN_ID (default: the
///                          # launcher's MACSI_DOMAIN_ID, else 0)
///   log_dir: logs          # relative to the launch file; <name>.log per process
///   stop_timeout_s: 5      # SIGTERM, then SIGKILL after this
///   program: /path/macsi   # the binary `node:` entries run (default: the running macsi)
///   processes:
///     - name: memory       # unique; the participant name peers report
///       node: memory       # runs `<program> node memory --name memory [--config FILE]`
///       config: memory.yaml  # relative to the launch file
///       on_exit: restart   # restart | stop_all (default) | ignore
///       max_restarts: 3
///       delay_s: 0         # wait before starting it (after the previous one)
///     - name: tool
///       command: [/bin/sh, -c, "echo hi"]   # any program instead of node:
/// The launch stops every process (in reverse order) on SIGINT/SIGTERM or when a stop_all
/// process exits, then removes the shared-memory files that dead processes left in /dev/shm
/// (ports of the launch's domain only).
/// Exit status: that of the stop_all process that ended the run, 0 after a signal.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "macsi/middleware/process.h"

namespace macsi::middleware {

struct LaunchProcess {
  std::string name;
  std::string node;                  ///< node type, or empty with command
  std::filesystem::path config;      ///< absolute after reading
  std::vector<std::string> command;  ///< program and arguments, when node is empty
  std::string on_exit = "stop_all";
  int max_restarts = 3;
  double delay_s = 0;
};

struct LaunchConfig {
  int domain_id = -1;  ///< -1: inherit MACSI_DOMAIN_ID or 0
  std::filesystem::path log_dir = "logs";
  double stop_timeout_s = 5;
  std::filesystem::path program;  ///< empty: the running executable
  std::vector<LaunchProcess> processes;
};

/// Reads and validates a launch file (paths made absolute relative to its folder).
LaunchConfig ReadLaunchFile(const std::filesystem::path& path);

class Launcher {
 public:
  explicit Launcher(LaunchConfig config);
  ~Launcher();
  /// Runs until a signal (via stop) or a stop_all process exits; returns the exit status.
  int Run(StopSignals& stop);

 private:
  struct Running;
  std::vector<std::string> Argv(const LaunchProcess& p) const;
  void Start(Running& r);
  LaunchConfig config_;
  std::vector<std::unique_ptr<Running>> running_;
};

}  // namespace macsi::middleware
