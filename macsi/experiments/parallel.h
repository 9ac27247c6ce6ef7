#pragma once
/// Runs many experiment runs as separate processes of this same executable, at most `jobs` at a
/// time (one per core by default), each with its own log file. Processes, not threads: runs share
/// nothing, and a crash or kill of one run does not take the others down.

#include <filesystem>
#include <string>
#include <vector>

namespace macsi::experiments {

struct ProcessRun {
  std::vector<std::string> args;   ///< arguments after the executable name
  std::filesystem::path log_file;  ///< stdout and stderr of the run
  std::string name;                ///< for progress output
};

struct ProcessResult {
  std::string name;
  int exit_code = -1;  ///< 128 + signal number when killed
  double wall_s = 0;
};

/// Runs all; returns in the order given. jobs <= 0 means the number of cores.
std::vector<ProcessResult> RunProcesses(const std::vector<ProcessRun>& runs, int jobs);

/// The path of the running executable (/proc/self/exe).
std::filesystem::path SelfExecutable();

}  // namespace macsi::experiments
