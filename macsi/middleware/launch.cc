#include "macsi/middleware/launch.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <set>
#include <thread>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"
#include "macsi/middleware/participant.h"

namespace macsi::middleware {

LaunchConfig ReadLaunchFile(const std::filesystem::path& path) {
  YamlReader r(LoadYamlFile(path), path.string());
  const std::filesystem::path dir = std::filesystem::absolute(path).parent_path();
  auto resolve = [&](const std::string& p) {
    const std::filesystem::path q(p);
    return q.is_absolute() ? q : dir / q;
  };
  LaunchConfig c;
  r.Read("domain_id", &c.domain_id);
  std::string log_dir = "logs", program;
  r.Read("log_dir", &log_dir);
  c.log_dir = resolve(log_dir);
  r.Read("stop_timeout_s", &c.stop_timeout_s);
  if (r.Read("program", &program)) c.program = resolve(program);
  std::set<std::string> names;
  for (YamlReader& pr : r.Sequence("processes")) {
    LaunchProcess p;
    pr.Require("name", &p.name);
    pr.Read("node", &p.node);
    std::string config;
    if (pr.Read("config", &config)) p.config = resolve(config);
    pr.Read("command", &p.command);
    pr.Read("on_exit", &p.on_exit);
    pr.Read("max_restarts", &p.max_restarts);
    pr.Read("delay_s", &p.delay_s);
    pr.Finish();
    if (p.name.empty() || p.name.find('/') != std::string::npos)
      Fail(pr.context(), ": name '", p.name, "' must be non-empty without '/'");
    if (!names.insert(p.name).second) Fail(pr.context(), ": process name '", p.name, "' used twice");
    if (p.node.empty() == p.command.empty()) Fail(pr.context(), ": give exactly one of 'node' and 'command'");
    if (!p.config.empty() && !std::filesystem::exists(p.config))
      Fail(pr.context(), ": config ", p.config.string(), " does not exist");
    if (p.on_exit != "stop_all" && p.on_exit != "restart" && p.on_exit != "ignore")
      Fail(pr.context(), ": on_exit '", p.on_exit, "' (expected stop_all, restart or ignore)");
    c.processes.push_back(std::move(p));
  }
  r.Finish();
  if (c.processes.empty()) Fail(path.string(), ": no processes");
  if (c.domain_id > 232) Fail(path.string(), ": domain_id ", c.domain_id, " outside 0..232");
  return c;
}

struct Launcher::Running {
  LaunchProcess spec;
  std::unique_ptr<ChildProcess> child;
  int restarts = 0;
  bool done = false;
};

Launcher::Launcher(LaunchConfig config) : config_(std::move(config)) {
  if (config_.program.empty()) config_.program = std::filesystem::read_symlink("/proc/self/exe");
}

Launcher::~Launcher() = default;

std::vector<std::string> Launcher::Argv(const LaunchProcess& p) const {
  if (!p.command.empty()) return p.command;
  std::vector<std::string> argv = {config_.program.string(), "node", p.node, "--name", p.name};
  if (!p.config.empty()) argv.insert(argv.end(), {"--config", p.config.string()});
  return argv;
}

void Launcher::Start(Running& r) {
  std::map<std::string, std::string> env;
  if (config_.domain_id >= 0) env["MACSI_DOMAIN_ID"] = std::to_string(config_.domain_id);
  const std::filesystem::path log = config_.log_dir / (r.spec.name + ".log");
  r.child = std::make_unique<ChildProcess>(Argv(r.spec), log, env);
  spdlog::info("launch: started {} (pid {}), log {}", r.spec.name, r.child->pid(), log.string());
}

int Launcher::Run(StopSignals& stop) {
  EnsureDirectory(config_.log_dir);
  ParticipantConfig domain;
  if (config_.domain_id >= 0) domain.domain_id = config_.domain_id;
  const int domain_id = config_.domain_id >= 0 ? config_.domain_id : ResolveDomainId(domain);
  const int cleaned = CleanZombieSharedMemory("/dev/shm", domain_id);
  if (cleaned) spdlog::info("launch: removed {} stale shared-memory files", cleaned);
  int status = 0;
  bool stopping = false;
  for (const auto& spec : config_.processes) {
    if (spec.delay_s > 0 && stop.Wait(spec.delay_s)) break;
    if (stop.stop_requested()) break;
    auto r = std::make_unique<Running>();
    r->spec = spec;
    Start(*r);
    running_.push_back(std::move(r));
  }
  // watch the children
  while (!stop.stop_requested() && !stopping) {
    stop.Wait(0.05);
    for (auto& r : running_) {
      if (r->done || !r->child) continue;
      const auto s = r->child->Wait(0);
      if (!s) continue;
      spdlog::log(*s == 0 ? spdlog::level::info : spdlog::level::warn, "launch: {} (pid {}) exited with status {}",
                  r->spec.name, r->child->pid(), *s);
      if (r->spec.on_exit == "restart" && r->restarts < r->spec.max_restarts) {
        ++r->restarts;
        spdlog::info("launch: restarting {} ({} of {})", r->spec.name, r->restarts, r->spec.max_restarts);
        Start(*r);
        continue;
      }
      r->done = true;
      if (r->spec.on_exit != "ignore") {
        status = *s;
        stopping = true;
        break;
      }
    }
    if (std::all_of(running_.begin(), running_.end(), [](const auto& r) { return r->done; })) break;
  }
  if (stop.stop_requested()) spdlog::info("launch: {} received, stopping", strsignal(stop.received()));
  // stop in reverse order of start: consumers before the services they use
  for (auto it = running_.rbegin(); it != running_.rend(); ++it) {
    Running& r = **it;
    if (r.done || !r.child || !r.child->running()) continue;
    const int s = r.child->Stop(config_.stop_timeout_s);
    spdlog::info("launch: stopped {} (status {})", r.spec.name, s);
  }
  const int removed = CleanZombieSharedMemory("/dev/shm", domain_id);
  if (removed) spdlog::info("launch: removed {} shared-memory files left by dead processes", removed);
  return status;
}

}  // namespace macsi::middleware
