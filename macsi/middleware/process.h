#pragma once
/// Child processes and stop signals for the node and launch framework.

#include <sys/types.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace macsi::middleware {

/// A child process started with fork/exec, stdout and stderr to a log file (appended) or
/// inherited. Not copyable; the destructor kills (SIGKILL) and reaps a child still running.
class ChildProcess {
 public:
  /// argv[0] is the program path. env entries are added to (or override) the parent's.
  ChildProcess(const std::vector<std::string>& argv, const std::filesystem::path& log_file = {},
               const std::map<std::string, std::string>& env = {});
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void Signal(int signo);
  /// Waits up to timeout_s for the exit; the exit status (exit code, or 128 + signal) or nullopt.
  std::optional<int> Wait(double timeout_s);
  /// SIGTERM, then SIGKILL after grace_s; returns the exit status.
  int Stop(double grace_s);
  std::optional<int> exit_status() const { return status_; }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

/// Blocks SIGINT and SIGTERM in the calling thread and every thread it starts afterwards
/// (construct it first in main, before any middleware thread), and lets the main thread wait
/// for them. The previous signal mask is restored on destruction.
class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  /// Waits up to timeout_s; the signal received (SIGINT/SIGTERM) or 0 on timeout. Once a
  /// signal arrived, stop_requested() stays true.
  int Wait(double timeout_s);
  bool stop_requested() const { return received_ != 0; }
  int received() const { return received_; }

 private:
  int received_ = 0;
  sigset_t previous_{};
};

}  // namespace macsi::middleware
