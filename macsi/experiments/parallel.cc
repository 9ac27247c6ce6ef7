#include "macsi/experiments/parallel.h"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <map>
#include <thread>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"

namespace macsi::experiments {

namespace fs = std::filesystem;

fs::path SelfExecutable() { return fs::read_symlink("/proc/self/exe"); }

std::vector<ProcessResult> RunProcesses(const std::vector<ProcessRun>& runs, int jobs) {
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::string exe = SelfExecutable().string();
  std::vector<ProcessResult> results(runs.size());
  std::map<pid_t, std::pair<size_t, std::chrono::steady_clock::time_point>> running;
  size_t next = 0, done = 0;
  while (done < runs.size()) {
    while (next < runs.size() && static_cast<int>(running.size()) < jobs) {
      const ProcessRun& r = runs[next];
      if (r.log_file.has_parent_path()) EnsureDirectory(r.log_file.parent_path());
      std::vector<std::string> argv_s = {exe};
      argv_s.insert(argv_s.end(), r.args.begin(), r.args.end());
      std::vector<char*> argv;
      for (auto& a : argv_s) argv.push_back(a.data());
      argv.push_back(nullptr);
      const pid_t pid = fork();
      if (pid < 0) Fail("cannot start a worker process: fork failed");
      if (pid == 0) {
        const int fd = ::open(r.log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
          dup2(fd, STDOUT_FILENO);
          dup2(fd, STDERR_FILENO);
          close(fd);
        }
        execv(exe.c_str(), argv.data());
        _exit(127);
      }
      results[next].name = r.name;
      running[pid] = {next, std::chrono::steady_clock::now()};
      std::fprintf(stderr, "started %s (pid %d, log %s)\n", r.name.c_str(), pid, r.log_file.c_str());
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      Fail("waiting for worker processes failed");
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    ProcessResult& res = results[it->second.first];
    res.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    running.erase(it);
    ++done;
    std::fprintf(stderr, "finished %s: exit %d after %.1f s (%zu/%zu)\n", res.name.c_str(), res.exit_code,
                 res.wall_s, done, runs.size());
  }
  return results;
}

}  // namespace macsi::experiments
