#include "macsi/middleware/node.h"

#include <unistd.h>

#include <spdlog/spdlog.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/memory/episodic_memory.h"
#include "macsi/middleware/memory_service.h"

namespace macsi::middleware {

void ReadNodeConfig(YamlReader& r, NodeConfig* c) {
  r.Read("required_peers", &c->required_peers);
  r.Read("on_peer_death", &c->on_peer_death);
  r.Finish();
  if (c->on_peer_death != "wait" && c->on_peer_death != "stop")
    Fail(r.context(), ": on_peer_death '", c->on_peer_death, "' (expected wait or stop)");
}

NodeContext::NodeContext(std::string name, std::filesystem::path config_path, YAML::Node config,
                         NodeConfig node_config, Participant* participant, StopSignals* stop)
    : name_(std::move(name)),
      config_path_(std::move(config_path)),
      config_(std::move(config)),
      node_config_(std::move(node_config)),
      participant_(participant),
      stop_(stop) {
  missing_.insert(node_config_.required_peers.begin(), node_config_.required_peers.end());
}

YamlReader NodeContext::Section(const std::string& key) const {
  const std::string context = (config_path_.empty() ? std::string("config") : config_path_.string()) + ": " + key;
  if (config_ && config_.IsMap() && config_[key]) return YamlReader(config_[key], context);
  return YamlReader(YAML::Node(YAML::NodeType::Map), context);
}

std::filesystem::path NodeContext::config_dir() const {
  return config_path_.empty() ? std::filesystem::current_path() : config_path_.parent_path();
}

std::filesystem::path NodeContext::Resolve(const std::string& path) const {
  const std::filesystem::path p(path);
  return p.is_absolute() ? p : config_dir() / p;
}

bool NodeContext::Sleep(double dt_s) {
  if (stop_requested()) return false;
  stop_->Wait(dt_s);
  return !stop_requested();
}

bool NodeContext::stop_requested() const { return stop_->stop_requested() || peer_stop_; }

void NodeContext::OnPeer(const PeerEvent& e) {
  const bool required = std::find(node_config_.required_peers.begin(), node_config_.required_peers.end(), e.name) !=
                        node_config_.required_peers.end();
  if (e.kind == PeerEvent::Kind::kDied)
    spdlog::warn("node {}: peer '{}' died (no sign of life within the lease)", name_, e.name);
  else
    spdlog::info("node {}: peer '{}' {}", name_, e.name, PeerEventName(e.kind));
  if (!required) return;
  std::lock_guard lock(mutex_);
  if (e.kind == PeerEvent::Kind::kJoined) {
    if (missing_.erase(e.name)) spdlog::info("node {}: required peer '{}' is up", name_, e.name);
    return;
  }
  missing_.insert(e.name);
  if (node_config_.on_peer_death == "stop") {
    spdlog::error("node {}: required peer '{}' {}; stopping", name_, e.name, PeerEventName(e.kind));
    peer_stop_ = true;
  } else {
    spdlog::warn("node {}: required peer '{}' {}; waiting for it to come back", name_, e.name, PeerEventName(e.kind));
  }
}

int RunNode(const std::string& node_type, const NodeMain& main, const std::filesystem::path& config_path,
            const std::string& instance_name) {
  const std::string name = instance_name.empty() ? node_type : instance_name;
  StopSignals stop;  // before any middleware thread exists
  YAML::Node root = config_path.empty() ? YAML::Node(YAML::NodeType::Map) : LoadYamlFile(config_path);
  if (!root.IsMap()) Fail(config_path.string(), ": expected a map of sections");
  const std::string context = config_path.empty() ? "config" : config_path.string();
  ParticipantConfig pc;
  if (root["middleware"]) {
    YamlReader r(root["middleware"], context + ": middleware");
    ReadParticipantConfig(r, &pc);
  }
  NodeConfig nc;
  if (root["node"]) {
    YamlReader r(root["node"], context + ": node");
    ReadNodeConfig(r, &nc);
  }
  // unknown top-level sections are errors: middleware, node and the node's own
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    if (key != "middleware" && key != "node" && key != node_type)
      Fail(context, ": unknown section '", key, "' (expected middleware, node, ", node_type, ")");
  }
  NodeContext* ctx_ptr = nullptr;
  std::mutex ctx_mutex;
  Participant participant(name, pc, [&](const PeerEvent& e) {
    std::lock_guard lock(ctx_mutex);
    if (ctx_ptr) ctx_ptr->OnPeer(e);
  });
  NodeContext ctx(name, config_path, root, nc, &participant, &stop);
  {
    std::lock_guard lock(ctx_mutex);
    ctx_ptr = &ctx;
  }
  spdlog::info("node {}: pid {} on domain {}", name, ::getpid(), participant.domain_id());
  int status = main(ctx);
  {
    std::lock_guard lock(ctx_mutex);
    ctx_ptr = nullptr;
  }
  if (status == 0) status = ctx.exit_status();
  spdlog::info("node {}: stopped ({})", name, stop.received() ? strsignal(stop.received()) : "done");
  return status;
}

void NodeRegistry::Add(const std::string& name, const std::string& description, NodeMain main) {
  MACSI_CHECK(!nodes_.count(name), "node ", name, " registered twice");
  nodes_[name] = {description, std::move(main)};
}

const NodeMain& NodeRegistry::Get(const std::string& name) const {
  auto it = nodes_.find(name);
  if (it == nodes_.end()) Fail("unknown node '", name, "' (known: ", Describe(), ")");
  return it->second.main;
}

std::string NodeRegistry::Describe() const {
  std::string s;
  for (const auto& [n, e] : nodes_) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// ---- memory node ------------------------------------------------------------------------------

int MemoryNodeMain(NodeContext& ctx) {
  YamlReader r = ctx.Section("memory");
  std::string database = "memory.db";
  r.Read("database", &database);
  r.Finish();
  const std::filesystem::path db = ctx.Resolve(database);
  EnsureDirectory(db.parent_path());
  memory::EpisodicMemory memory(db);
  const memory::Snapshot s = memory.snapshot();
  spdlog::info("memory: {} ({} entities, step {})", db.string(), s.entities.size(), s.step);
  MemoryServer server(ctx.participant(), memory);
  while (ctx.Sleep(0.5)) {
  }
  spdlog::info("memory: served {} requests", server.handled());
  return 0;
}

int MemoryProbeNodeMain(NodeContext& ctx) {
  YamlReader r = ctx.Section("memory_probe");
  int entities = 20;
  r.Read("entities", &entities);
  r.Finish();
  MemoryClient client(ctx.participant(), ctx.name() + "-" + std::to_string(::getpid()));
  while (!client.WaitForServer(0.5))
    if (!ctx.Sleep(0)) return 1;
  int acked = 0;
  for (int i = 0; i < entities && !ctx.stop_requested(); ++i) {
    memory::EntityRecord e;
    e.id = 1000 + i;
    e.category = memory::Category::kObject;
    e.label = "probe_" + std::to_string(i);
    e.position = Vec3(0.3, 0.01 * i, 0.1);
    e.view_ids = {i};
    if (client.Upsert(e)) ++acked;
  }
  const bool meta = client.SetTask("probe") && client.SetPeoplePresent({"caregiver"});
  const auto snap = client.Snapshot();
  int found = 0;
  if (snap)
    for (const auto& e : snap->entities)
      if (e.id >= 1000 && e.id < 1000 + entities && e.label == "probe_" + std::to_string(e.id - 1000)) ++found;
  const bool ok = meta && snap && acked == entities && found == entities && snap->current_task == "probe";
  spdlog::info("memory_probe: {} of {} updates acknowledged, {} found in the snapshot: {}", acked, entities, found,
               ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}

void AddMiddlewareNodes(NodeRegistry& registry) {
  registry.Add("memory", "the episodic memory (ego-sphere) served over DDS, persisted in SQLite", MemoryNodeMain);
  registry.Add("memory_probe", "writes and reads back entities through the memory node (a smoke test)",
               MemoryProbeNodeMain);
}

}  // namespace macsi::middleware
