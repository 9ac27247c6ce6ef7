#include "macsi/curiosity/parameter_space.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::curiosity {

namespace {

// Reflects x into [lo, hi] (a mirror at each bound, repeated as often as needed).
double Reflect(double x, double lo, double hi) {
  const double w = hi - lo;
  if (w <= 0.0) return lo;
  double y = std::fmod(x - lo, 2.0 * w);
  if (y < 0.0) y += 2.0 * w;
  if (y > w) y = 2.0 * w - y;
  return std::min(hi, std::max(lo, lo + y));
}

void CheckShare(double v, const std::string& context, const char* key) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0)
    Fail(context, ": ", key, " = ", v, " (expected a number in [0, 1])");
}

}  // namespace

void ParameterSpace::Validate(const std::string& context) const {
  std::set<std::string> names;
  auto check_name = [&](const std::string& name) {
    if (name.empty()) Fail(context, ": a parameter has an empty name");
    if (!names.insert(name).second) Fail(context, ": parameter '", name, "' is declared twice");
  };
  for (const ContinuousParameter& p : continuous) {
    check_name(p.name);
    if (!std::isfinite(p.min) || !std::isfinite(p.max) || p.min > p.max)
      Fail(context, ": parameter '", p.name, "' has range [", p.min, ", ", p.max,
           "] (expected finite min <= max)");
  }
  for (const DiscreteParameter& p : discrete) {
    check_name(p.name);
    if (p.values.empty()) Fail(context, ": discrete parameter '", p.name, "' has no values");
    std::set<std::string> values;
    for (const std::string& v : p.values)
      if (!values.insert(v).second)
        Fail(context, ": discrete parameter '", p.name, "' lists value '", v, "' twice");
  }
}

void ParameterSpace::Read(YamlReader& reader) {
  if (reader.Has("continuous")) {
    continuous.clear();
    for (YamlReader& item : reader.Sequence("continuous")) {
      ContinuousParameter p;
      item.Require("name", &p.name);
      item.Require("min", &p.min);
      item.Require("max", &p.max);
      item.Finish();
      continuous.push_back(p);
    }
  }
  reader.Allow("continuous");
  if (reader.Has("discrete")) {
    discrete.clear();
    for (YamlReader& item : reader.Sequence("discrete")) {
      DiscreteParameter p;
      item.Require("name", &p.name);
      item.Require("values", &p.values);
      item.Finish();
      discrete.push_back(p);
    }
  }
  reader.Allow("discrete");
  reader.Finish();
  Validate(reader.context());
}

bool ParameterSpace::Has(const std::string& name) const {
  for (const ContinuousParameter& p : continuous)
    if (p.name == name) return true;
  for (const DiscreteParameter& p : discrete)
    if (p.name == name) return true;
  return false;
}

double ParameterSample::Continuous(const std::string& name) const {
  auto it = continuous.find(name);
  if (it == continuous.end()) Fail("parameter sample has no continuous parameter '", name, "'");
  return it->second;
}

const std::string& ParameterSample::Discrete(const std::string& name) const {
  auto it = discrete.find(name);
  if (it == discrete.end()) Fail("parameter sample has no discrete parameter '", name, "'");
  return it->second;
}

nlohmann::json ToJson(const ParameterSample& sample) {
  nlohmann::json j = nlohmann::json::object();
  j["continuous"] = nlohmann::json::object();
  for (const auto& [k, v] : sample.continuous) j["continuous"][k] = v;
  j["discrete"] = nlohmann::json::object();
  for (const auto& [k, v] : sample.discrete) j["discrete"][k] = v;
  return j;
}

ParameterSample ParameterSampleFromJson(const nlohmann::json& j, const std::string& context) {
  if (!j.is_object() || !j.contains("continuous") || !j.contains("discrete") ||
      !j["continuous"].is_object() || !j["discrete"].is_object() || j.size() != 2)
    Fail(context, ": expected {\"continuous\": {...}, \"discrete\": {...}}, got ", j.dump());
  ParameterSample s;
  for (const auto& [k, v] : j["continuous"].items()) {
    if (!v.is_number()) Fail(context, ": continuous parameter '", k, "' is not a number");
    s.continuous[k] = v.get<double>();
  }
  for (const auto& [k, v] : j["discrete"].items()) {
    if (!v.is_string()) Fail(context, ": discrete parameter '", k, "' is not a string");
    s.discrete[k] = v.get<std::string>();
  }
  return s;
}

void LocalExplorationConfig::Validate(const std::string& context) const {
  CheckShare(share, context, "share");
  CheckShare(discrete_resample, context, "discrete_resample");
  if (!std::isfinite(perturbation) || perturbation < 0.0)
    Fail(context, ": perturbation = ", perturbation, " (expected a number >= 0)");
}

void LocalExplorationConfig::Read(YamlReader& reader) {
  reader.Read("share", &share);
  reader.Read("perturbation", &perturbation);
  reader.Read("discrete_resample", &discrete_resample);
  reader.Finish();
  Validate(reader.context());
}

ParameterSample SampleUniform(const ParameterSpace& space, Rng& rng) {
  ParameterSample s;
  for (const ContinuousParameter& p : space.continuous)
    s.continuous[p.name] = p.min == p.max ? p.min : rng.Uniform(p.min, p.max);
  for (const DiscreteParameter& p : space.discrete)
    s.discrete[p.name] = p.values[static_cast<size_t>(rng.UniformInt(static_cast<int>(p.values.size())))];
  return s;
}

ParameterSample SampleNear(const ParameterSpace& space, const ParameterSample& centre,
                           const LocalExplorationConfig& config, Rng& rng) {
  ParameterSample s;
  for (const ContinuousParameter& p : space.continuous) {
    const double c = centre.Continuous(p.name);
    const double sigma = config.perturbation * (p.max - p.min);
    s.continuous[p.name] = Reflect(c + rng.Normal(0.0, sigma), p.min, p.max);
  }
  for (const DiscreteParameter& p : space.discrete) {
    const std::string& c = centre.Discrete(p.name);
    bool known = false;
    for (const std::string& v : p.values) known = known || v == c;
    if (!known) Fail("parameter '", p.name, "' has value '", c, "', not one of the space's values");
    if (rng.Bernoulli(config.discrete_resample))
      s.discrete[p.name] = p.values[static_cast<size_t>(rng.UniformInt(static_cast<int>(p.values.size())))];
    else
      s.discrete[p.name] = c;
  }
  return s;
}

ParameterSample SampleParameters(const ParameterSpace& space,
                                 std::span<const ParameterEpisode> past,
                                 const LocalExplorationConfig& config, Rng& rng) {
  if (space.empty()) return {};
  double total = 0.0;
  for (const ParameterEpisode& e : past) total += e.progress;
  if (config.share > 0.0 && total > 0.0 && rng.Bernoulli(config.share)) {
    // a past episode, with probability proportional to the progress it produced
    double u = rng.Uniform() * total;
    size_t pick = past.size() - 1;
    for (size_t i = 0; i < past.size(); ++i) {
      if (past[i].progress > 0.0 && u < past[i].progress) {
        pick = i;
        break;
      }
      u -= past[i].progress;
    }
    while (past[pick].progress <= 0.0) --pick;  // guards rounding at the end of the list
    return SampleNear(space, past[pick].parameters, config, rng);
  }
  return SampleUniform(space, rng);
}

}  // namespace macsi::curiosity
