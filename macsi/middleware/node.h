#pragma once
/// One module as one process: `macsi node <name> [--config FILE]`.
///
/// A node's config file is YAML with a `middleware:` section (ParticipantConfig), a `node:`
/// section (NodeConfig: which peers it needs and what to do when one dies) and a section of
/// its own, named after the node (e.g. `memory:`), that only the node's function reads.
/// RunNode() blocks SIGINT/SIGTERM before any middleware thread exists, joins the domain as a
/// participant named after the node, logs every peer that joins, leaves or dies, and calls
/// the node's function, which loops on NodeContext::Sleep() until it returns false.
///
/// Adding a module is one NodeRegistry::Add() line in the composition root (the `node`
/// command) with a function that builds the module from its config section and wires it to
/// publishers and subscribers.

#include <atomic>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "macsi/common/yaml_reader.h"
#include "macsi/middleware/participant.h"
#include "macsi/middleware/process.h"

namespace macsi::middleware {

struct NodeConfig {
  /// Peers (node names) this node needs; their death is reported and handled per on_peer_death.
  std::vector<std::string> required_peers;
  /// "wait": keep running and wait for the peer to come back; "stop": stop cleanly (exit 3).
  std::string on_peer_death = "wait";
};
void ReadNodeConfig(YamlReader& r, NodeConfig* config);

class NodeContext {
 public:
  NodeContext(std::string name, std::filesystem::path config_path, YAML::Node config, NodeConfig node_config,
              Participant* participant, StopSignals* stop);

  const std::string& name() const { return name_; }
  Participant& participant() { return *participant_; }
  /// The node's own section (`<name>:`), or a null node when absent; relative paths in it are
  /// relative to config_dir().
  YamlReader Section(const std::string& key) const;
  std::filesystem::path config_dir() const;
  /// Resolves a path from the config relative to the config file's folder.
  std::filesystem::path Resolve(const std::string& path) const;

  /// Sleeps up to dt_s; false when the node must stop (SIGINT/SIGTERM, or a required peer
  /// died and on_peer_death is "stop").
  bool Sleep(double dt_s);
  bool stop_requested() const;
  /// Exit status for main: 0 after a signal, 3 after a required peer's death.
  int exit_status() const { return peer_stop_ ? 3 : 0; }

  /// Called by the participant's peer callback.
  void OnPeer(const PeerEvent& e);

 private:
  std::string name_;
  std::filesystem::path config_path_;
  YAML::Node config_;
  NodeConfig node_config_;
  Participant* participant_;
  StopSignals* stop_;
  std::atomic<bool> peer_stop_{false};
  std::mutex mutex_;
  std::set<std::string> missing_;  // required peers currently dead
};

/// A node's body: runs until ctx.Sleep() says stop; returns the process exit status.
using NodeMain = std::function<int(NodeContext& ctx)>;

/// Runs one node of type node_type (whose config section is `<node_type>:`) in this process
/// as participant instance_name (what peers report; default the type). config_path may be empty.
int RunNode(const std::string& node_type, const NodeMain& main, const std::filesystem::path& config_path,
            const std::string& instance_name = "");

/// The nodes a composition root offers, by name.
class NodeRegistry {
 public:
  void Add(const std::string& name, const std::string& description, NodeMain main);
  bool Has(const std::string& name) const { return nodes_.count(name) > 0; }
  const NodeMain& Get(const std::string& name) const;
  /// "memory (the episodic memory...), ..." for help texts and errors.
  std::string Describe() const;

 private:
  struct Entry {
    std::string description;
    NodeMain main;
  };
  std::map<std::string, Entry> nodes_;
};

// ---- the nodes this folder provides -------------------------------------------------------------

/// `memory:` section: database (path of the SQLite file, relative to the config file;
/// default memory.db beside it).
int MemoryNodeMain(NodeContext& ctx);
/// `memory_probe:` section: entities (count, default 20). Writes that many entities, the task
/// and the people through the memory service, reads the snapshot back and exits 0 when all
/// are there (1 otherwise): the smallest distributed run `macsi launch` can show.
int MemoryProbeNodeMain(NodeContext& ctx);

/// Registers memory and memory_probe.
void AddMiddlewareNodes(NodeRegistry& registry);

}  // namespace macsi::middleware
