#include "macsi/action/chain.h"

#include <functional>
#include <set>

#include <yaml-cpp/yaml.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::action {

namespace {

struct StepSchema {
  std::set<std::string> args;
  std::set<std::string> words;
};

// The elementary steps the executor knows and the arguments each accepts.
const std::map<std::string, StepSchema>& Schemas() {
  static const std::map<std::string, StepSchema> kSchemas = {
      {"speak", {{}, {"text"}}},
      {"look", {{"at", "duration"}, {"wait"}}},
      {"open", {{"aperture", "duration"}, {}}},
      {"grasp", {{"duration", "settle"}, {"type"}}},
      {"release", {{"duration"}, {}}},
      {"reach",
       {{"at", "yaw", "tilt", "toward", "roll", "duration", "speed"}, {"orientation", "constraint", "until", "guard", "path", "best_effort"}}},
      {"push", {{"direction", "speed", "after_contact", "max_travel", "contact_force", "ramp"}, {"guard"}}},
      {"home", {{"duration"}, {"guard"}}},
      {"wait", {{"duration"}, {}}},
      {"stop", {{}, {}}},
  };
  return kSchemas;
}

const std::map<std::string, std::set<std::string>>& WordValues() {
  static const std::map<std::string, std::set<std::string>> kValues = {
      {"wait", {"yes", "no"}},
      {"type", {"pinch"}},
      {"orientation", {"top_down", "keep", "toward"}},
      {"constraint", {"closing_axis", "pose"}},
      {"until", {"contact"}},
      {"guard", {"none", "all"}},
      {"path", {"line", "joint"}},
      {"best_effort", {"yes", "no"}},
  };
  return kValues;
}

std::string Scalar(const YAML::Node& n, const std::string& context) {
  if (!n.IsScalar()) Fail(context, ": expected a number, a word or an expression");
  return n.as<std::string>();
}

std::vector<std::pair<std::string, Expression>> ReadNamedExpressions(const YAML::Node& node, bool ordered_list,
                                                                      const std::string& context) {
  std::vector<std::pair<std::string, Expression>> out;
  if (!node || node.IsNull()) return out;
  auto add = [&](const YAML::Node& key, const YAML::Node& value) {
    const std::string name = key.as<std::string>();
    for (const auto& [n, e] : out)
      if (n == name) Fail(context, ": '", name, "' defined twice");
    out.emplace_back(name, Expression::Parse(Scalar(value, context + ": " + name), context + ": " + name));
  };
  if (ordered_list) {
    if (!node.IsSequence()) Fail(context, ": expected a list of {name: expression}");
    for (size_t i = 0; i < node.size(); ++i) {
      const YAML::Node item = node[i];
      if (!item.IsMap() || item.size() != 1)
        Fail(context, "[", i, "]: expected one {name: expression}");
      for (const auto& kv : item) add(kv.first, kv.second);
    }
  } else {
    if (!node.IsMap()) Fail(context, ": expected a map of name: value");
    for (const auto& kv : node) add(kv.first, kv.second);
  }
  return out;
}

StepSpec ReadStep(const YAML::Node& node, const std::string& context) {
  if (!node.IsMap()) Fail(context, ": a step is a map with `do:` or `chain:`");
  StepSpec step;
  step.context = context;
  if (node["do"] && node["chain"]) Fail(context, ": a step has either `do:` or `chain:`, not both");
  if (node["chain"]) {
    step.chain = Scalar(node["chain"], context);
    for (const auto& kv : node) {
      const std::string key = kv.first.as<std::string>();
      if (key == "chain") continue;
      if (key != "with") Fail(context, ": unknown key '", key, "' (an included chain takes `chain` and `with`)");
      if (!kv.second.IsMap()) Fail(context, ": `with` must be a map of parameter: expression");
      for (const auto& w : kv.second) {
        const std::string name = w.first.as<std::string>();
        step.args.emplace(name, Expression::Parse(Scalar(w.second, context + ": with: " + name),
                                                  context + ": with: " + name));
      }
    }
    return step;
  }
  if (!node["do"]) Fail(context, ": a step needs `do:` (an elementary step) or `chain:`");
  step.kind = Scalar(node["do"], context);
  const auto it = Schemas().find(step.kind);
  if (it == Schemas().end()) {
    std::string known;
    for (const auto& [k, s] : Schemas()) known += (known.empty() ? "" : ", ") + k;
    Fail(context, ": unknown step '", step.kind, "' (steps: ", known, ")");
  }
  const StepSchema& schema = it->second;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    if (key == "do") continue;
    const std::string ctx = context + ": " + key;
    if (schema.words.count(key)) {
      const std::string word = Scalar(kv.second, ctx);
      const auto values = WordValues().find(key);
      if (values != WordValues().end() && !values->second.count(word)) {
        std::string known;
        for (const auto& v : values->second) known += (known.empty() ? "" : ", ") + v;
        Fail(ctx, ": unknown value '", word, "' (values: ", known, ")");
      }
      step.words[key] = word;
    } else if (schema.args.count(key)) {
      step.args.emplace(key, Expression::Parse(Scalar(kv.second, ctx), ctx));
    } else {
      std::string known;
      for (const auto& a : schema.args) known += (known.empty() ? "" : ", ") + a;
      for (const auto& w : schema.words) known += (known.empty() ? "" : ", ") + w;
      Fail(context, ": step '", step.kind, "' has no argument '", key, "' (arguments: ", known, ")");
    }
  }
  return step;
}

}  // namespace

ChainLibrary ChainLibrary::Builtin() { return FromYaml(DefaultChainsYaml(), "built-in chains"); }

ChainLibrary ChainLibrary::FromYamlFile(const std::filesystem::path& path) {
  return FromYaml(ReadFile(path), path.string());
}

ChainLibrary ChainLibrary::FromYaml(const std::string& text, const std::string& context) {
  const YAML::Node root = LoadYamlString(text, context);
  YamlReader top(root, context);
  ChainLibrary lib;
  for (YamlReader& c : top.Sequence("chains")) {
    ChainSpec chain;
    c.Require("name", &chain.name);
    chain.context = context + ": chain '" + chain.name + "'";
    c.Read("doc", &chain.doc);
    std::string arm_y;
    if (c.Read("arm_y", &arm_y)) chain.arm_y = Expression::Parse(arm_y, chain.context + ": arm_y");
    c.Allow("params");
    c.Allow("let");
    c.Allow("steps");
    chain.params = ReadNamedExpressions(c.node()["params"], false, chain.context + ": params");
    chain.let = ReadNamedExpressions(c.node()["let"], true, chain.context + ": let");
    const YAML::Node steps = c.node()["steps"];
    if (!steps || !steps.IsSequence() || steps.size() == 0) Fail(chain.context, ": needs a non-empty list `steps`");
    for (size_t i = 0; i < steps.size(); ++i)
      chain.steps.push_back(ReadStep(steps[i], chain.context + ": steps[" + std::to_string(i) + "]"));
    c.Finish();
    if (lib.chains_.count(chain.name)) Fail(context, ": chain '", chain.name, "' defined twice");
    lib.chains_.emplace(chain.name, std::move(chain));
  }
  top.Finish();
  return lib;
}

void ChainLibrary::Merge(const ChainLibrary& other) {
  for (const auto& [name, chain] : other.chains_) chains_[name] = chain;
  Validate();
}

void ChainLibrary::Validate() const {
  // includes resolve and never loop
  std::function<void(const std::string&, std::vector<std::string>&)> visit =
      [&](const std::string& name, std::vector<std::string>& path) {
        for (const std::string& p : path)
          if (p == name) {
            std::string cycle;
            for (const std::string& q : path) cycle += q + " -> ";
            Fail("chain '", path.front(), "' includes itself: ", cycle, name);
          }
        const ChainSpec& c = Get(name);
        path.push_back(name);
        for (const StepSpec& s : c.steps) {
          if (s.chain.empty()) continue;
          if (!Has(s.chain)) Fail(s.context, ": includes unknown chain '", s.chain, "'");
          visit(s.chain, path);
        }
        path.pop_back();
      };
  for (const auto& [name, chain] : chains_) {
    std::vector<std::string> path;
    visit(name, path);
    // `with:` overrides name parameters of the included chain
    for (const StepSpec& s : chain.steps) {
      if (s.chain.empty()) continue;
      const auto params = AllParams(s.chain);
      for (const auto& [arg, e] : s.args) {
        bool known = false;
        for (const auto& [p, pe] : params) known |= p == arg;
        if (!known) Fail(s.context, ": chain '", s.chain, "' has no parameter '", arg, "'");
      }
    }
  }
}

const ChainSpec& ChainLibrary::Get(const std::string& name) const {
  const auto it = chains_.find(name);
  if (it == chains_.end()) {
    std::string known;
    for (const auto& [k, c] : chains_) known += (known.empty() ? "" : ", ") + k;
    Fail("unknown action '", name, "' (actions: ", known, ")");
  }
  return it->second;
}

std::vector<std::string> ChainLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& [k, c] : chains_) out.push_back(k);
  return out;
}

std::vector<std::pair<std::string, Expression>> ChainLibrary::AllParams(const std::string& name) const {
  std::vector<std::pair<std::string, Expression>> out;
  std::function<void(const std::string&, int)> collect = [&](const std::string& n, int depth) {
    if (depth > 32) return;
    const ChainSpec& c = Get(n);
    for (const auto& [p, e] : c.params) {
      bool seen = false;
      for (const auto& [q, f] : out) seen |= q == p;
      if (!seen) out.emplace_back(p, e);
    }
    for (const StepSpec& s : c.steps)
      if (!s.chain.empty() && Has(s.chain)) collect(s.chain, depth + 1);
  };
  collect(name, 0);
  return out;
}

}  // namespace macsi::action
