#include "macsi/curiosity/learner.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/curiosity/interest.h"

namespace macsi::curiosity {

namespace {

constexpr const char* kStateFormat = "macsi.curiosity.learner_state";
constexpr int kStateVersion = 1;

const nlohmann::json& Field(const nlohmann::json& j, const char* key, const std::string& context) {
  if (!j.is_object() || !j.contains(key)) Fail(context, ": missing key '", key, "'");
  return j[key];
}

int IntField(const nlohmann::json& j, const char* key, const std::string& context) {
  const nlohmann::json& v = Field(j, key, context);
  if (!v.is_number_integer()) Fail(context, ": key '", key, "' is not an integer");
  return v.get<int>();
}

std::string StringField(const nlohmann::json& j, const char* key, const std::string& context) {
  const nlohmann::json& v = Field(j, key, context);
  if (!v.is_string()) Fail(context, ": key '", key, "' is not a string");
  return v.get<std::string>();
}

const nlohmann::json& ArrayField(const nlohmann::json& j, const char* key,
                                 const std::string& context) {
  const nlohmann::json& v = Field(j, key, context);
  if (!v.is_array()) Fail(context, ": key '", key, "' is not a list");
  return v;
}

ChoiceMode ChoiceModeFromName(const std::string& name, const std::string& context) {
  for (ChoiceMode m : {ChoiceMode::kWarmup, ChoiceMode::kGreedy, ChoiceMode::kProportional,
                       ChoiceMode::kUniform, ChoiceMode::kRandom})
    if (name == ChoiceModeName(m)) return m;
  Fail(context, ": unknown choice mode '", name, "'");
}

}  // namespace

const char* ChoiceModeName(ChoiceMode mode) {
  switch (mode) {
    case ChoiceMode::kWarmup: return "warmup";
    case ChoiceMode::kGreedy: return "greedy";
    case ChoiceMode::kProportional: return "proportional";
    case ChoiceMode::kUniform: return "uniform";
    case ChoiceMode::kRandom: return "random";
  }
  return "?";
}

CuriosityLearner::CuriosityLearner(CuriosityConfig config, std::vector<std::string> tasks, Rng rng)
    : config_(std::move(config)), tasks_(std::move(tasks)) {
  config_.Validate();
  if (tasks_.empty()) Fail("curiosity learner: no tasks");
  std::set<std::string> seen;
  for (const std::string& t : tasks_) {
    if (t.empty()) Fail("curiosity learner: a task has an empty label");
    if (!seen.insert(t).second) Fail("curiosity learner: task '", t, "' is listed twice");
  }
  parameter_rng_ = rng.Fork();
  select_rng_ = rng.Fork();
  ClearState();
}

void CuriosityLearner::ClearState() {
  const size_t pairs = tasks_.size() * config_.strategies.size();
  steps_ = 0;
  pending_.reset();
  histories_.assign(pairs, {});
  episodes_.assign(pairs, {});
  measured_interests_.assign(pairs, 0.0);
  interests_.assign(pairs, 0.0);
}

void CuriosityLearner::UpdateInterests() {
  double sum = 0.0, best = 0.0;
  int measured = 0;
  for (size_t p = 0; p < histories_.size(); ++p) {
    if (histories_[p].size() < static_cast<size_t>(kMinMeasuredSamples)) continue;
    sum += measured_interests_[p];
    best = measured == 0 ? measured_interests_[p] : std::max(best, measured_interests_[p]);
    ++measured;
  }
  double unmeasured = 0.0;
  if (measured > 0)
    unmeasured = config_.unmeasured_interest == UnmeasuredInterest::kMax ? best : sum / measured;
  for (size_t p = 0; p < histories_.size(); ++p)
    interests_[p] = histories_[p].size() < static_cast<size_t>(kMinMeasuredSamples)
                        ? unmeasured
                        : measured_interests_[p];
}

size_t CuriosityLearner::PairIndex(int task, int strategy) const {
  return static_cast<size_t>(task) * config_.strategies.size() + static_cast<size_t>(strategy);
}

void CuriosityLearner::CheckPair(int task, int strategy, const char* who) const {
  if (task < 0 || task >= num_tasks())
    Fail("curiosity learner: ", who, ": task index ", task, " (expected 0..", num_tasks() - 1, ")");
  if (strategy < 0 || strategy >= num_strategies())
    Fail("curiosity learner: ", who, ": strategy index ", strategy, " (expected 0..",
         num_strategies() - 1, ")");
}

const std::string& CuriosityLearner::task_name(int task) const {
  CheckPair(task, 0, "task_name");
  return tasks_[static_cast<size_t>(task)];
}

const std::string& CuriosityLearner::strategy_name(int strategy) const {
  CheckPair(0, strategy, "strategy_name");
  return config_.strategies[static_cast<size_t>(strategy)].name;
}

int CuriosityLearner::TaskIndex(std::string_view label) const {
  for (size_t i = 0; i < tasks_.size(); ++i)
    if (tasks_[i] == label) return static_cast<int>(i);
  Fail("curiosity learner: unknown task '", label, "'");
}

int CuriosityLearner::StrategyIndex(std::string_view name) const {
  for (size_t i = 0; i < config_.strategies.size(); ++i)
    if (config_.strategies[i].name == name) return static_cast<int>(i);
  Fail("curiosity learner: unknown strategy '", name, "'");
}

int CuriosityLearner::PickGreedy() {
  const double best = *std::max_element(interests_.begin(), interests_.end());
  std::vector<int> ties;
  for (size_t i = 0; i < interests_.size(); ++i)
    if (interests_[i] == best) ties.push_back(static_cast<int>(i));
  return ties[static_cast<size_t>(select_rng_.UniformInt(static_cast<int>(ties.size())))];
}

int CuriosityLearner::PickProportional() {
  double total = 0.0;
  for (double v : interests_) total += v;
  const int pairs = static_cast<int>(interests_.size());
  if (!(total > 0.0)) return select_rng_.UniformInt(pairs);
  double u = select_rng_.Uniform() * total;
  int last_positive = 0;
  for (int i = 0; i < pairs; ++i) {
    const double v = interests_[static_cast<size_t>(i)];
    if (v <= 0.0) continue;
    if (u < v) return i;
    u -= v;
    last_positive = i;
  }
  return last_positive;  // rounding at the end of the list
}

Choice CuriosityLearner::Choose() {
  if (pending_)
    Fail("curiosity learner: Choose() called again before Report() of (", task_name(pending_->task),
         ", ", strategy_name(pending_->strategy), ")");
  const int strategies = num_strategies();
  Choice c;
  int pair = 0;
  if (config_.selection == SelectionRule::kRandom) {
    c.task = select_rng_.UniformInt(num_tasks());
    c.strategy = select_rng_.UniformInt(strategies);
    c.mode = ChoiceMode::kRandom;
    pair = static_cast<int>(PairIndex(c.task, c.strategy));
  } else {
    std::vector<int> young;
    for (size_t i = 0; i < histories_.size(); ++i)
      if (histories_[i].size() < static_cast<size_t>(config_.warmup_samples))
        young.push_back(static_cast<int>(i));
    if (!young.empty()) {
      pair = young[static_cast<size_t>(select_rng_.UniformInt(static_cast<int>(young.size())))];
      c.mode = ChoiceMode::kWarmup;
    } else {
      const double u = select_rng_.Uniform();
      if (u < config_.greedy_share) {
        pair = PickGreedy();
        c.mode = ChoiceMode::kGreedy;
      } else if (u < config_.greedy_share + config_.proportional_share) {
        pair = PickProportional();
        c.mode = ChoiceMode::kProportional;
      } else {
        pair = select_rng_.UniformInt(static_cast<int>(histories_.size()));
        c.mode = ChoiceMode::kUniform;
      }
    }
    c.task = pair / strategies;
    c.strategy = pair % strategies;
  }
  // lower level: the action's parameters within the chosen strategy
  c.parameters = SampleParameters(config_.strategies[static_cast<size_t>(c.strategy)].parameters,
                                  episodes_[static_cast<size_t>(pair)],
                                  config_.local_exploration, parameter_rng_);
  pending_ = c;
  return c;
}

void CuriosityLearner::Report(int task, int strategy, double competence) {
  CheckPair(task, strategy, "Report");
  if (!pending_)
    Fail("curiosity learner: Report(", task_name(task), ", ", strategy_name(strategy),
         ") without a pending Choose()");
  if (pending_->task != task || pending_->strategy != strategy)
    Fail("curiosity learner: Report(", task_name(task), ", ", strategy_name(strategy),
         ") but the pending choice is (", task_name(pending_->task), ", ",
         strategy_name(pending_->strategy), ")");
  if (!std::isfinite(competence))
    Fail("curiosity learner: Report(", task_name(task), ", ", strategy_name(strategy),
         "): competence ", competence, " is not a finite number");
  const size_t p = PairIndex(task, strategy);
  std::vector<double>& history = histories_[p];
  const double progress = history.empty() ? 0.0 : std::abs(competence - history.back());
  history.push_back(competence);
  episodes_[p].push_back({pending_->parameters, progress});
  measured_interests_[p] = curiosity::Interest(
      history, config_.window, config_.strategies[static_cast<size_t>(strategy)].cost, config_.small_sample);
  UpdateInterests();
  ++steps_;
  pending_.reset();
}

std::span<const double> CuriosityLearner::History(int task, int strategy) const {
  CheckPair(task, strategy, "History");
  return histories_[PairIndex(task, strategy)];
}

std::span<const ParameterEpisode> CuriosityLearner::Episodes(int task, int strategy) const {
  CheckPair(task, strategy, "Episodes");
  return episodes_[PairIndex(task, strategy)];
}

double CuriosityLearner::Interest(int task, int strategy) const {
  CheckPair(task, strategy, "Interest");
  return interests_[PairIndex(task, strategy)];
}

std::vector<PairInterest> CuriosityLearner::Interests() const {
  std::vector<PairInterest> out;
  for (int t = 0; t < num_tasks(); ++t)
    for (int s = 0; s < num_strategies(); ++s) {
      const size_t p = PairIndex(t, s);
      const int n = static_cast<int>(histories_[p].size());
      out.push_back({t, s, n, n >= kMinMeasuredSamples, interests_[p]});
    }
  return out;
}

nlohmann::json CuriosityLearner::InterestMapJson() const {
  nlohmann::json j = nlohmann::json::object();
  for (int t = 0; t < num_tasks(); ++t)
    for (int s = 0; s < num_strategies(); ++s)
      j[task_name(t)][strategy_name(s)] = interests_[PairIndex(t, s)];
  return j;
}

nlohmann::json CuriosityLearner::StateToJson() const {
  nlohmann::json j;
  j["format"] = kStateFormat;
  j["version"] = kStateVersion;
  j["config"] = ToJson(config_);
  j["tasks"] = tasks_;
  j["steps"] = steps_;
  j["select_rng"] = select_rng_.State();
  j["parameter_rng"] = parameter_rng_.State();
  if (pending_) {
    j["pending"] = {{"task", pending_->task},
                    {"strategy", pending_->strategy},
                    {"mode", ChoiceModeName(pending_->mode)},
                    {"parameters", ToJson(pending_->parameters)}};
  } else {
    j["pending"] = nullptr;
  }
  j["pairs"] = nlohmann::json::array();
  for (int t = 0; t < num_tasks(); ++t)
    for (int s = 0; s < num_strategies(); ++s) {
      const size_t p = PairIndex(t, s);
      nlohmann::json jp;
      jp["task"] = task_name(t);
      jp["strategy"] = strategy_name(s);
      jp["competences"] = histories_[p];
      jp["parameters"] = nlohmann::json::array();
      for (const ParameterEpisode& e : episodes_[p]) jp["parameters"].push_back(ToJson(e.parameters));
      j["pairs"].push_back(jp);
    }
  return j;
}

void CuriosityLearner::StateFromJson(const nlohmann::json& state) {
  StateFromJson(state, "curiosity state");
}

void CuriosityLearner::StateFromJson(const nlohmann::json& state, const std::string& context) {
  if (StringField(state, "format", context) != kStateFormat)
    Fail(context, ": format is not '", kStateFormat, "'");
  if (IntField(state, "version", context) != kStateVersion)
    Fail(context, ": version ", state["version"].dump(), " (expected ", kStateVersion, ")");
  if (Field(state, "config", context) != ToJson(config_))
    Fail(context, ": written with another curiosity config: ", state["config"].dump(),
         " (this learner's: ", ToJson(config_).dump(), ")");
  if (Field(state, "tasks", context) != nlohmann::json(tasks_))
    Fail(context, ": written for tasks ", state["tasks"].dump(), " (this learner's: ",
         nlohmann::json(tasks_).dump(), ")");

  // parse into temporaries; the learner changes only once everything has been read
  Rng select_rng, parameter_rng;
  select_rng.SetState(StringField(state, "select_rng", context));
  parameter_rng.SetState(StringField(state, "parameter_rng", context));
  const int steps = IntField(state, "steps", context);

  const size_t pairs = tasks_.size() * config_.strategies.size();
  const nlohmann::json& jpairs = ArrayField(state, "pairs", context);
  if (jpairs.size() != pairs)
    Fail(context, ": ", jpairs.size(), " pairs (expected ", pairs, ")");
  std::vector<std::vector<double>> histories(pairs);
  std::vector<std::vector<ParameterEpisode>> episodes(pairs);
  std::vector<double> measured_interests(pairs, 0.0);
  size_t total = 0;
  for (int t = 0; t < num_tasks(); ++t)
    for (int s = 0; s < num_strategies(); ++s) {
      const size_t p = PairIndex(t, s);
      const std::string where = context + ": pairs[" + std::to_string(p) + "]";
      const nlohmann::json& jp = jpairs[p];
      if (StringField(jp, "task", where) != task_name(t) ||
          StringField(jp, "strategy", where) != strategy_name(s))
        Fail(where, ": expected the pair (", task_name(t), ", ", strategy_name(s), ")");
      const nlohmann::json& jc = ArrayField(jp, "competences", where);
      const nlohmann::json& jparams = ArrayField(jp, "parameters", where);
      if (jc.size() != jparams.size())
        Fail(where, ": ", jc.size(), " competences but ", jparams.size(), " parameter samples");
      for (size_t k = 0; k < jc.size(); ++k) {
        if (!jc[k].is_number()) Fail(where, ": competences[", k, "] is not a number");
        const double g = jc[k].get<double>();
        if (!std::isfinite(g)) Fail(where, ": competences[", k, "] is not finite");
        const double progress = histories[p].empty() ? 0.0 : std::abs(g - histories[p].back());
        histories[p].push_back(g);
        episodes[p].push_back(
            {ParameterSampleFromJson(jparams[k], where + ": parameters[" + std::to_string(k) + "]"),
             progress});
      }
      measured_interests[p] = curiosity::Interest(
          histories[p], config_.window, config_.strategies[static_cast<size_t>(s)].cost, config_.small_sample);
      total += histories[p].size();
    }
  if (steps < 0 || static_cast<size_t>(steps) != total)
    Fail(context, ": steps = ", steps, " but the pairs hold ", total, " competences");

  std::optional<Choice> pending;
  const nlohmann::json& jpending = Field(state, "pending", context);
  if (!jpending.is_null()) {
    const std::string where = context + ": pending";
    Choice c;
    c.task = IntField(jpending, "task", where);
    c.strategy = IntField(jpending, "strategy", where);
    if (c.task < 0 || c.task >= num_tasks() || c.strategy < 0 || c.strategy >= num_strategies())
      Fail(where, ": pair index out of range");
    c.mode = ChoiceModeFromName(StringField(jpending, "mode", where), where);
    c.parameters = ParameterSampleFromJson(Field(jpending, "parameters", where), where);
    pending = c;
  }

  select_rng_ = select_rng;
  parameter_rng_ = parameter_rng;
  steps_ = steps;
  pending_ = std::move(pending);
  histories_ = std::move(histories);
  episodes_ = std::move(episodes);
  measured_interests_ = std::move(measured_interests);
  UpdateInterests();
}

void CuriosityLearner::SaveState(const std::filesystem::path& path) const {
  WriteFileAtomic(path, StateToJson().dump(1) + "\n");
}

void CuriosityLearner::LoadState(const std::filesystem::path& path) {
  const nlohmann::json state = nlohmann::json::parse(ReadFile(path), nullptr, false);
  if (state.is_discarded()) Fail(path.string(), ": not valid JSON");
  StateFromJson(state, path.string());
}

}  // namespace macsi::curiosity
