#include "macsi/experiments/progress.h"

#include <unistd.h>

#include <cstdio>

namespace macsi::experiments {

Progress::Progress(std::string label, int total, bool enabled)
    : label_(std::move(label)), total_(total > 0 ? total : 1), enabled_(enabled), tty_(isatty(STDERR_FILENO)),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (enabled_ && tty_ && !finished_ && last_decile_ >= 0) std::fputc('\n', stderr);
}

void Progress::Update(int done, const std::string& status) {
  if (!enabled_) return;
  if (start_done_ < 0) {
    start_done_ = done;  // a resumed run counts its rate from where it resumed
    start_ = std::chrono::steady_clock::now();
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const int fresh = done - start_done_;
  const double eta = fresh > 0 ? elapsed / fresh * (total_ - done) : 0;
  const int width = 30;
  const int filled = static_cast<int>(width * static_cast<double>(done) / total_);
  if (tty_) {
    std::string bar(filled, '#');
    bar.resize(width, '.');
    std::fprintf(stderr, "\r[%s] %d/%d %s  %.0fs elapsed, eta %.0fs  %s\033[K", bar.c_str(), done, total_,
                 label_.c_str(), elapsed, eta, status.c_str());
    std::fflush(stderr);
    last_decile_ = 0;
  } else {
    const int decile = 10 * done / total_;
    if (decile != last_decile_) {
      last_decile_ = decile;
      std::fprintf(stderr, "%d/%d %s (%d%%), %.0fs elapsed, eta %.0fs %s\n", done, total_, label_.c_str(),
                   100 * done / total_, elapsed, eta, status.c_str());
    }
  }
}

void Progress::Finish(const std::string& status) {
  if (!enabled_ || finished_) return;
  Update(total_, status);
  if (tty_) std::fputc('\n', stderr);
  finished_ = true;
}

}  // namespace macsi::experiments
