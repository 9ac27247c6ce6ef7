#pragma once
/// A terminal progress bar for long runs: redrawn in place on a terminal, one line per 10 % when
/// stderr is a file or a pipe (logs of parallel workers stay readable).

#include <chrono>
#include <string>

namespace macsi::experiments {

class Progress {
 public:
  /// label: what is counted ("steps", "pushes"); total: expected count; enabled: false = silent.
  Progress(std::string label, int total, bool enabled = true);
  ~Progress();
  /// Reports done items (0..total) with an optional short status text.
  void Update(int done, const std::string& status = "");
  void Finish(const std::string& status = "");

 private:
  std::string label_;
  int total_;
  bool enabled_, tty_;
  int last_decile_ = -1;
  bool finished_ = false;
  std::chrono::steady_clock::time_point start_;
  int start_done_ = -1;
};

}  // namespace macsi::experiments
