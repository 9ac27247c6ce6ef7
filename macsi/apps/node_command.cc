// `macsi node <name> [--config FILE] [--name INSTANCE]`: one module as one process over DDS.
// The composition root of the distributed run: each module's node function is registered here.
#include <cstdlib>

#include "macsi/apps/commands.h"
#include "macsi/middleware/node.h"

namespace macsi::apps {

namespace {
middleware::NodeRegistry Nodes() {
  middleware::NodeRegistry registry;
  middleware::AddMiddlewareNodes(registry);  // memory, memory_probe
  // sim, perception, curiosity, action, caregiver: one Add() each once the experiment loop exists
  return registry;
}
}  // namespace

void AddNodeCommand(CLI::App& app) {
  struct Options {
    std::string type, config, name;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "node", "Run one module as a process over DDS (" + Nodes().Describe() + "); stops on SIGINT/SIGTERM");
  cmd->add_option("type", o->type, "Node to run: " + Nodes().Describe())->required();
  cmd->add_option("--config", o->config, "YAML with middleware:, node: and the node's own section");
  cmd->add_option("--name", o->name, "Instance name peers report (default: the node type)");
  cmd->callback([o] {
    const middleware::NodeRegistry registry = Nodes();
    const int status = middleware::RunNode(o->type, registry.Get(o->type), o->config, o->name);
    if (status != 0) std::exit(status);
  });
}

}  // namespace macsi::apps
