#include "macsi/curiosity/curiosity_config.h"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::curiosity {

namespace {

void CheckShare(double v, const std::string& context, const char* key) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0)
    Fail(context, ": ", key, " = ", v, " (expected a number in [0, 1])");
}

}  // namespace

void StrategySpec::Read(YamlReader& reader) {
  reader.Require("name", &name);
  reader.Read("cost", &cost);
  reader.Section("parameters", [&](YamlReader& params) { parameters.Read(params); });
  reader.Finish();
}

std::vector<StrategySpec> DefaultStrategies() {
  return {{"push", 1.0, {}}, {"take_lift_throw", 1.5, {}}, {"ask_human", 2.0, {}}};
}

const char* SelectionRuleName(SelectionRule rule) {
  return rule == SelectionRule::kRandom ? "random" : "sgim";
}

const char* UnmeasuredInterestName(UnmeasuredInterest rule) {
  return rule == UnmeasuredInterest::kMax ? "max" : "mean";
}

void CuriosityConfig::Validate(const std::string& context) const {
  if (!std::isfinite(c1)) Fail(context, ": c1 = ", c1, " (expected a finite number)");
  if (window < 2 || window % 2 != 0)
    Fail(context, ": window = ", window, " (expected an even integer >= 2)");
  if (warmup_samples < 0)
    Fail(context, ": warmup_samples = ", warmup_samples, " (expected >= 0)");
  CheckShare(greedy_share, context, "greedy_share");
  CheckShare(proportional_share, context, "proportional_share");
  CheckShare(uniform_share, context, "uniform_share");
  const double sum = greedy_share + proportional_share + uniform_share;
  if (std::abs(sum - 1.0) > 1e-9)
    Fail(context, ": greedy_share + proportional_share + uniform_share = ", sum,
         " (expected 1)");
  if (strategies.empty()) Fail(context, ": no strategies");
  std::set<std::string> names;
  for (const StrategySpec& s : strategies) {
    if (s.name.empty()) Fail(context, ": a strategy has an empty name");
    if (!names.insert(s.name).second)
      Fail(context, ": strategy '", s.name, "' is declared twice");
    if (!std::isfinite(s.cost) || !(s.cost > 0.0))
      Fail(context, ": strategy '", s.name, "' has cost ", s.cost,
           " (expected a finite number > 0)");
    s.parameters.Validate(context + ": strategy '" + s.name + "' parameters");
  }
  local_exploration.Validate(context + ": local_exploration");
}

void CuriosityConfig::Read(YamlReader& reader) {
  std::string rule = SelectionRuleName(selection);
  if (reader.Read("selection", &rule)) {
    if (rule == "sgim") selection = SelectionRule::kSgimActs;
    else if (rule == "random") selection = SelectionRule::kRandom;
    else Fail(reader.context(), ": selection = '", rule, "' (expected sgim or random)");
  }
  reader.Read("c1", &c1);
  reader.Read("window", &window);
  reader.Read("warmup_samples", &warmup_samples);
  std::string unmeasured = UnmeasuredInterestName(unmeasured_interest);
  if (reader.Read("unmeasured_interest", &unmeasured)) {
    if (unmeasured == "mean") unmeasured_interest = UnmeasuredInterest::kMean;
    else if (unmeasured == "max") unmeasured_interest = UnmeasuredInterest::kMax;
    else Fail(reader.context(), ": unmeasured_interest = '", unmeasured, "' (expected mean or max)");
  }
  std::string small = SmallSampleRuleName(small_sample);
  if (reader.Read("small_sample", &small)) {
    if (small == "pad") small_sample = SmallSampleRule::kPad;
    else if (small == "window") small_sample = SmallSampleRule::kWindow;
    else Fail(reader.context(), ": small_sample = '", small, "' (expected pad or window)");
  }
  reader.Read("greedy_share", &greedy_share);
  reader.Read("proportional_share", &proportional_share);
  reader.Read("uniform_share", &uniform_share);
  if (reader.Has("strategies")) {
    strategies.clear();
    for (YamlReader& item : reader.Sequence("strategies")) {
      StrategySpec s;
      s.Read(item);
      strategies.push_back(std::move(s));
    }
  }
  reader.Allow("strategies");
  reader.Section("local_exploration", [&](YamlReader& local) { local_exploration.Read(local); });
  reader.Finish();
  Validate(reader.context());
}

nlohmann::json ToJson(const CuriosityConfig& config) {
  nlohmann::json j;
  j["selection"] = SelectionRuleName(config.selection);
  j["c1"] = config.c1;
  j["window"] = config.window;
  j["warmup_samples"] = config.warmup_samples;
  j["unmeasured_interest"] = UnmeasuredInterestName(config.unmeasured_interest);
  j["small_sample"] = SmallSampleRuleName(config.small_sample);
  j["greedy_share"] = config.greedy_share;
  j["proportional_share"] = config.proportional_share;
  j["uniform_share"] = config.uniform_share;
  j["strategies"] = nlohmann::json::array();
  for (const StrategySpec& s : config.strategies) {
    nlohmann::json js;
    js["name"] = s.name;
    js["cost"] = s.cost;
    js["parameters"]["continuous"] = nlohmann::json::array();
    for (const ContinuousParameter& p : s.parameters.continuous)
      js["parameters"]["continuous"].push_back({{"name", p.name}, {"min", p.min}, {"max", p.max}});
    js["parameters"]["discrete"] = nlohmann::json::array();
    for (const DiscreteParameter& p : s.parameters.discrete)
      js["parameters"]["discrete"].push_back({{"name", p.name}, {"values", p.values}});
    j["strategies"].push_back(js);
  }
  j["local_exploration"] = {{"share", config.local_exploration.share},
                            {"perturbation", config.local_exploration.perturbation},
                            {"discrete_resample", config.local_exploration.discrete_resample}};
  return j;
}

}  // namespace macsi::curiosity
