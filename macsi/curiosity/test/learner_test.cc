#include "macsi/curiosity/learner.h"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <limits>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/curiosity/competence.h"
#include "macsi/curiosity/interest.h"

namespace macsi::curiosity {
namespace {

// A synthetic learner, no images: the competence of a (task, strategy) episode is a function of
// how often the task and the pair were practised before it, plus optional Gaussian noise.
class SyntheticWorld {
 public:
  using Curve = std::function<double(int task, int strategy, int task_practice, int pair_practice)>;

  SyntheticWorld(int tasks, int strategies, Curve curve, double noise = 0.0, uint64_t seed = 99)
      : strategies_(strategies), curve_(std::move(curve)), noise_(noise), rng_(seed),
        task_practice_(static_cast<size_t>(tasks), 0),
        pair_practice_(static_cast<size_t>(tasks * strategies), 0) {}

  double Episode(int task, int strategy) {
    int& tp = task_practice_[static_cast<size_t>(task)];
    int& pp = pair_practice_[static_cast<size_t>(task * strategies_ + strategy)];
    const double g = curve_(task, strategy, tp, pp) + (noise_ > 0 ? rng_.Normal(0.0, noise_) : 0.0);
    ++tp;
    ++pp;
    return g;
  }

 private:
  int strategies_;
  Curve curve_;
  double noise_;
  Rng rng_;
  std::vector<int> task_practice_;
  std::vector<int> pair_practice_;
};

std::vector<Choice> RunSteps(CuriosityLearner& learner, SyntheticWorld& world, int steps) {
  std::vector<Choice> out;
  for (int i = 0; i < steps; ++i) {
    Choice c = learner.Choose();
    learner.Report(c.task, c.strategy, world.Episode(c.task, c.strategy));
    out.push_back(c);
  }
  return out;
}

int CountTask(const std::vector<Choice>& choices, int task, size_t from = 0,
              size_t to = std::numeric_limits<size_t>::max()) {
  int n = 0;
  for (size_t i = from; i < std::min(to, choices.size()); ++i) n += choices[i].task == task;
  return n;
}

CuriosityConfig OneStrategy(double cost = 1.0) {
  CuriosityConfig c;
  c.strategies = {{"act", cost, {}}};
  return c;
}

TEST(LearnerTest, WarmupSweepSamplesEveryPairOnceFirst) {
  CuriosityLearner learner(CuriosityConfig{}, {"a", "b", "c", "d", "e"}, Rng(1));
  SyntheticWorld world(5, 3, [](int, int, int, int) { return 0.0; });
  std::vector<Choice> choices = RunSteps(learner, world, 15);
  std::vector<int> seen(15, 0);
  for (const Choice& c : choices) {
    EXPECT_EQ(c.mode, ChoiceMode::kWarmup);
    ++seen[static_cast<size_t>(c.task * 3 + c.strategy)];
  }
  EXPECT_EQ(seen, std::vector<int>(15, 1));
  EXPECT_NE(learner.Choose().mode, ChoiceMode::kWarmup);
}

TEST(LearnerTest, ConcentratesOnTheTaskWhoseCompetenceIsStillRising) {
  // task 0 is mastered at once, task 1 keeps rising, task 2 never improves
  SyntheticWorld world(3, 1, [](int task, int, int practice, int) {
    if (task == 0) return practice == 0 ? -1.0 : 2.0;
    if (task == 1) return -1.0 + 0.3 * practice;
    return -1.0;
  }, 0.02);
  CuriosityLearner learner(OneStrategy(), {"mastered", "rising", "hopeless"}, Rng(7));
  std::vector<Choice> choices = RunSteps(learner, world, 100);
  const int rising = CountTask(choices, 1);
  EXPECT_GT(rising, 70) << "rising task chosen " << rising << " / 100";
  EXPECT_GT(learner.Interest(1, 0), 10 * learner.Interest(0, 0));
  EXPECT_GT(learner.Interest(1, 0), 10 * learner.Interest(2, 0));
}

TEST(LearnerTest, LeavesAMasteredTask) {
  // task 0 rises steeply for 8 episodes then is mastered; task 1 rises slowly throughout
  SyntheticWorld world(2, 1, [](int task, int, int practice, int) {
    if (task == 0) return -1.0 + 0.5 * std::min(practice, 8);
    return -1.0 + 0.1 * practice;
  }, 0.01);
  CuriosityLearner learner(OneStrategy(), {"early", "late"}, Rng(3));
  std::vector<Choice> choices = RunSteps(learner, world, 120);
  // first it focuses on the steep task ...
  EXPECT_GE(CountTask(choices, 0, 0, 12), 8);
  // ... and once it is mastered it leaves it for the slowly rising one
  const int early_late = CountTask(choices, 0, 60, 120);
  EXPECT_LE(early_late, 9) << "mastered task still chosen " << early_late << " / 60";
  EXPECT_LT(learner.Interest(0, 0), learner.Interest(1, 0));
}

TEST(LearnerTest, PrefersTheCheaperOfTwoEquallyProgressingStrategies) {
  CuriosityConfig config;
  config.strategies = {{"dear", 2.0, {}}, {"cheap", 1.0, {}}};
  // the same competence curve for both strategies, in the pair's own practice
  SyntheticWorld world(1, 2, [](int, int, int, int pair_practice) {
    return -1.0 + 0.2 * pair_practice;
  });
  CuriosityLearner learner(config, {"object"}, Rng(5));
  std::vector<Choice> choices = RunSteps(learner, world, 100);
  int cheap = 0;
  for (const Choice& c : choices) cheap += c.strategy == 1;
  EXPECT_GT(cheap, 70) << "cheap strategy chosen " << cheap << " / 100";
  EXPECT_NEAR(learner.Interest(0, 1) / learner.Interest(0, 0), 2.0, 1e-9);
}

TEST(LearnerTest, NeverStarvesAPair) {
  // one pair is far more interesting than the other fourteen, which never progress
  SyntheticWorld world(5, 3, [](int task, int strategy, int, int pair_practice) {
    return task == 4 && strategy == 0 ? 0.5 * pair_practice : -1.0;
  });
  CuriosityLearner learner(CuriosityConfig{}, {"a", "b", "c", "d", "e"}, Rng(13));
  const int steps = 3000;
  RunSteps(learner, world, steps);
  // every pair is drawn with probability >= uniform_share / 15 = 1 % at every step
  for (int t = 0; t < 5; ++t)
    for (int s = 0; s < 3; ++s)
      EXPECT_GE(learner.History(t, s).size(), 15u) << "pair (" << t << ", " << s << ")";
  EXPECT_GT(learner.History(4, 0).size(), 2000u);
}

TEST(LearnerTest, SelectionSharesMatchTheConfig) {
  SyntheticWorld world(5, 3, [](int task, int, int practice, int) { return 0.1 * task * practice; },
                       0.05);
  CuriosityLearner learner(CuriosityConfig{}, {"a", "b", "c", "d", "e"}, Rng(17));
  const int n = 20000;
  std::vector<Choice> choices = RunSteps(learner, world, 15 + n);
  int greedy = 0, proportional = 0, uniform = 0;
  for (size_t i = 15; i < choices.size(); ++i) {
    greedy += choices[i].mode == ChoiceMode::kGreedy;
    proportional += choices[i].mode == ChoiceMode::kProportional;
    uniform += choices[i].mode == ChoiceMode::kUniform;
  }
  const CuriosityConfig& c = learner.config();
  // binomial standard deviations are below 0.0035
  EXPECT_NEAR(greedy / double(n), c.greedy_share, 0.015);
  EXPECT_NEAR(proportional / double(n), c.proportional_share, 0.015);
  EXPECT_NEAR(uniform / double(n), c.uniform_share, 0.015);
}

TEST(LearnerTest, GreedyPicksTheHighestInterestAndBreaksTiesUniformly) {
  CuriosityConfig config = OneStrategy();
  config.greedy_share = 1.0;
  config.proportional_share = 0.0;
  config.uniform_share = 0.0;
  config.warmup_samples = 0;
  // all interests 0: ties over the three tasks, drawn uniformly
  {
    CuriosityLearner learner(config, {"a", "b", "c"}, Rng(2));
    SyntheticWorld flat(3, 1, [](int, int, int, int) { return 1.0; });
    std::vector<Choice> choices = RunSteps(learner, flat, 3000);
    for (int t = 0; t < 3; ++t) EXPECT_NEAR(CountTask(choices, t) / 3000.0, 1.0 / 3, 0.03);
  }
  // once every pair is measured (a warm-up of 2 samples each) and task 2 shows progress, every
  // choice is task 2
  {
    config.warmup_samples = 2;
    CuriosityLearner learner(config, {"a", "b", "c"}, Rng(2));
    SyntheticWorld world(3, 1, [](int task, int, int practice, int) {
      return task == 2 ? practice : 0.0;
    });
    std::vector<Choice> choices = RunSteps(learner, world, 60);
    for (size_t i = 0; i < 6; ++i) EXPECT_EQ(choices[i].mode, ChoiceMode::kWarmup);
    for (size_t i = 6; i < choices.size(); ++i) {
      EXPECT_EQ(choices[i].task, 2) << "step " << i;
      EXPECT_EQ(choices[i].mode, ChoiceMode::kGreedy);
    }
  }
}

TEST(LearnerTest, ProportionalChoicesFollowInterest) {
  CuriosityConfig config = OneStrategy();
  config.greedy_share = 0.0;
  config.proportional_share = 1.0;
  config.uniform_share = 0.0;
  // constant slopes 1 and 3 in practice: interests 1 : 3 once windows are full
  SyntheticWorld world(2, 1, [](int task, int, int practice, int) {
    return (task == 0 ? 1.0 : 3.0) * practice;
  });
  CuriosityLearner learner(config, {"slow", "fast"}, Rng(21));
  std::vector<Choice> choices = RunSteps(learner, world, 4000);
  EXPECT_NEAR(CountTask(choices, 1, 100) / 3900.0, 0.75, 0.03);
}

TEST(LearnerTest, RandomBaselineIgnoresInterest) {
  CuriosityConfig config;
  config.selection = SelectionRule::kRandom;
  SyntheticWorld world(5, 3, [](int task, int strategy, int, int pair_practice) {
    return task == 4 && strategy == 0 ? 0.5 * pair_practice : -1.0;
  });
  CuriosityLearner learner(config, {"a", "b", "c", "d", "e"}, Rng(13));
  const int steps = 6000;
  std::vector<Choice> choices = RunSteps(learner, world, steps);
  std::vector<int> strategy_count(3, 0);
  for (const Choice& c : choices) {
    EXPECT_EQ(c.mode, ChoiceMode::kRandom);
    ++strategy_count[static_cast<size_t>(c.strategy)];
  }
  for (int t = 0; t < 5; ++t) EXPECT_NEAR(CountTask(choices, t) / double(steps), 0.2, 0.02);
  for (int s = 0; s < 3; ++s) EXPECT_NEAR(strategy_count[static_cast<size_t>(s)] / double(steps), 1.0 / 3, 0.02);
  // interests are still tracked, for logging
  EXPECT_GT(learner.Interest(4, 0), 0.0);
}

TEST(LearnerTest, InterestsAreTheFormulaOfTheHistories) {
  SyntheticWorld world(3, 3, [](int task, int strategy, int practice, int) {
    return 0.1 * (task + 1) * practice - 0.05 * strategy;
  }, 0.1);
  CuriosityLearner learner(CuriosityConfig{}, {"a", "b", "c"}, Rng(8));
  RunSteps(learner, world, 80);
  nlohmann::json map = learner.InterestMapJson();
  int total = 0;
  for (const PairInterest& p : learner.Interests()) {
    const double cost = learner.config().strategies[static_cast<size_t>(p.strategy)].cost;
    ASSERT_TRUE(p.measured);
    const double expected = Interest(learner.History(p.task, p.strategy), 4, cost);
    EXPECT_DOUBLE_EQ(p.interest, expected);
    EXPECT_DOUBLE_EQ(learner.Interest(p.task, p.strategy), expected);
    EXPECT_DOUBLE_EQ(
        map[learner.task_name(p.task)][learner.strategy_name(p.strategy)].get<double>(), expected);
    EXPECT_EQ(p.samples, static_cast<int>(learner.History(p.task, p.strategy).size()));
    total += p.samples;
  }
  EXPECT_EQ(total, 80);
  EXPECT_EQ(learner.steps(), 80);
}

TEST(LearnerTest, UnmeasuredPairsGetTheMeanOrTheMaxOfTheMeasuredOnes) {
  for (UnmeasuredInterest rule : {UnmeasuredInterest::kMean, UnmeasuredInterest::kMax}) {
    CuriosityConfig config;
    config.unmeasured_interest = rule;
    SyntheticWorld world(4, 3, [](int task, int strategy, int practice, int) {
      return 0.2 * (task + 1) * practice - 0.1 * strategy;
    }, 0.05);
    CuriosityLearner learner(config, {"a", "b", "c", "d"}, Rng(6));
    int steps_with_both = 0;
    for (int step = 0; step < 60; ++step) {
      Choice c = learner.Choose();
      learner.Report(c.task, c.strategy, world.Episode(c.task, c.strategy));
      double sum = 0.0, best = 0.0;
      int measured = 0;
      for (const PairInterest& p : learner.Interests()) {
        EXPECT_EQ(p.measured, p.samples >= kMinMeasuredSamples);
        if (!p.measured) continue;
        const double cost = config.strategies[static_cast<size_t>(p.strategy)].cost;
        EXPECT_DOUBLE_EQ(p.interest, Interest(learner.History(p.task, p.strategy), 4, cost));
        sum += p.interest;
        best = measured == 0 ? p.interest : std::max(best, p.interest);
        ++measured;
      }
      const double expected =
          measured == 0 ? 0.0 : (rule == UnmeasuredInterest::kMax ? best : sum / measured);
      bool any_unmeasured = false;
      for (const PairInterest& p : learner.Interests())
        if (!p.measured) {
          EXPECT_DOUBLE_EQ(p.interest, expected) << "step " << step;
          any_unmeasured = true;
        }
      steps_with_both += any_unmeasured && measured > 0;
    }
    EXPECT_GT(steps_with_both, 5);  // the check above was exercised
  }
}

TEST(LearnerTest, EpisodesRecordParametersAndProgress) {
  CuriosityConfig config = OneStrategy();
  config.strategies[0].parameters.continuous = {{"height", 0.05, 0.15}};
  CuriosityLearner learner(config, {"a"}, Rng(4));
  std::vector<double> gammas = {-1.0, 0.5, 0.25};
  std::vector<ParameterSample> params;
  for (double g : gammas) {
    Choice c = learner.Choose();
    params.push_back(c.parameters);
    EXPECT_GE(c.parameters.Continuous("height"), 0.05);
    EXPECT_LE(c.parameters.Continuous("height"), 0.15);
    learner.Report(c.task, c.strategy, g);
  }
  std::span<const ParameterEpisode> e = learner.Episodes(0, 0);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].parameters, params[0]);
  EXPECT_DOUBLE_EQ(e[0].progress, 0.0);
  EXPECT_DOUBLE_EQ(e[1].progress, 1.5);
  EXPECT_DOUBLE_EQ(e[2].progress, 0.25);
}

CuriosityConfig ConfigWithSpaces() {
  CuriosityConfig config;
  config.strategies[0].parameters.continuous = {{"stroke", 0.05, 0.20}};
  config.strategies[0].parameters.discrete = {{"side", {"left", "right"}}};
  config.strategies[1].parameters.continuous = {{"height", 0.05, 0.15}};
  config.strategies[2].parameters.discrete = {{"change", {"flip", "rotate", "translate"}}};
  return config;
}

SyntheticWorld NoisyWorld() {
  return SyntheticWorld(5, 3, [](int task, int strategy, int practice, int) {
    return -1.0 + 0.1 * (task + 1) * std::min(practice, 6 + 3 * strategy);
  }, 0.2, 31);
}

// A synthetic recogniser without images: each object has a number of distinct views; an episode
// shows a new random view with a probability that depends on the strategy (the caregiver changes
// the view most often, pushing least); the recogniser ranks the object first when the view is
// known, else second; the view is learned after recognition. Competence is Appendix A's.
double ViewWorldShareOnObject(SelectionRule rule, int object, int seeds) {
  const std::vector<int> views = {2, 3, 1, 4, 10};  // dog, ball, bear, car, cubes
  const std::vector<double> change = {0.3, 0.7, 0.8};
  int on_object = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    CuriosityConfig config;
    config.selection = rule;
    CuriosityLearner learner(config, {"dog", "ball", "bear", "car", "cubes"},
                             Rng::Stream(static_cast<uint64_t>(seed), "curiosity"));
    Rng world(static_cast<uint64_t>(seed) * 7 + 1);
    std::vector<std::vector<bool>> known(views.size());
    std::vector<int> shown(views.size());
    for (size_t b = 0; b < views.size(); ++b) {
      known[b].assign(static_cast<size_t>(views[b]), false);
      shown[b] = world.UniformInt(views[b]);
    }
    for (int step = 0; step < 75; ++step) {
      Choice c = learner.Choose();
      const size_t b = static_cast<size_t>(c.task);
      if (world.Bernoulli(change[static_cast<size_t>(c.strategy)]))
        shown[b] = world.UniformInt(views[b]);
      const int n = static_cast<int>(std::count(known[b].begin(), known[b].end(), true));
      std::optional<RankedLabel> first, second;
      if (known[b][static_cast<size_t>(shown[b])]) {
        first = RankedLabel{learner.task_name(c.task), 0.9, n};
        second = RankedLabel{"other", 0.3, 1};
      } else if (n > 0) {
        first = RankedLabel{"other", 0.4, 1};
        second = RankedLabel{learner.task_name(c.task), 0.3, n};
      }
      const double gamma = Competence(first, second, learner.task_name(c.task)).value;
      known[b][static_cast<size_t>(shown[b])] = true;
      learner.Report(c.task, c.strategy, gamma);
      on_object += c.task == object;
    }
  }
  return on_object / (75.0 * seeds);
}

TEST(LearnerTest, SpendsMoreTimeThanRandomOnTheObjectWithMostViews) {
  const double sgim = ViewWorldShareOnObject(SelectionRule::kSgimActs, 4, 100);
  const double random = ViewWorldShareOnObject(SelectionRule::kRandom, 4, 100);
  EXPECT_NEAR(random, 0.2, 0.02);
  EXPECT_GT(sgim, random + 0.04) << "share on the cubes: sgim " << sgim << ", random " << random;
  // and less than random on the object with a single view
  EXPECT_LT(ViewWorldShareOnObject(SelectionRule::kSgimActs, 2, 100),
            ViewWorldShareOnObject(SelectionRule::kRandom, 2, 100));
}

TEST(LearnerTest, DeterministicGivenTheRng) {
  const std::vector<std::string> tasks = {"dog", "ball", "bear", "car", "cubes"};
  CuriosityLearner a(ConfigWithSpaces(), tasks, Rng::Stream(1000, "curiosity"));
  CuriosityLearner b(ConfigWithSpaces(), tasks, Rng::Stream(1000, "curiosity"));
  CuriosityLearner c(ConfigWithSpaces(), tasks, Rng::Stream(1001, "curiosity"));
  SyntheticWorld wa = NoisyWorld(), wb = NoisyWorld(), wc = NoisyWorld();
  std::vector<Choice> ra = RunSteps(a, wa, 75), rb = RunSteps(b, wb, 75), rc = RunSteps(c, wc, 75);
  bool differs = false;
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_EQ(ra[i].task, rb[i].task);
    EXPECT_EQ(ra[i].strategy, rb[i].strategy);
    EXPECT_EQ(ra[i].mode, rb[i].mode);
    EXPECT_EQ(ra[i].parameters, rb[i].parameters);
    differs = differs || ra[i].task != rc[i].task || ra[i].strategy != rc[i].strategy;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.StateToJson(), b.StateToJson());
}

TEST(LearnerTest, ResumeFromASavedStateEqualsAnUninterruptedRun) {
  const std::vector<std::string> tasks = {"dog", "ball", "bear", "car", "cubes"};
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / "curiosity_resume_test";
  std::filesystem::remove_all(dir);
  const std::filesystem::path state = dir / "curiosity_state.json";

  for (SelectionRule rule : {SelectionRule::kSgimActs, SelectionRule::kRandom}) {
    CuriosityConfig config = ConfigWithSpaces();
    config.selection = rule;
    // uninterrupted
    CuriosityLearner whole(config, tasks, Rng::Stream(7, "curiosity"));
    SyntheticWorld world_whole = NoisyWorld();
    std::vector<Choice> expected = RunSteps(whole, world_whole, 75);

    // interrupted after step 31; resumed by a new learner built with another seed
    CuriosityLearner first(config, tasks, Rng::Stream(7, "curiosity"));
    SyntheticWorld world = NoisyWorld();
    std::vector<Choice> got = RunSteps(first, world, 31);
    first.SaveState(state);
    CuriosityLearner resumed(config, tasks, Rng(12345));
    resumed.LoadState(state);
    EXPECT_EQ(resumed.StateToJson(), first.StateToJson());
    std::vector<Choice> rest = RunSteps(resumed, world, 75 - 31);
    got.insert(got.end(), rest.begin(), rest.end());

    ASSERT_EQ(got.size(), expected.size());
    for (size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].task, expected[i].task) << "step " << i;
      EXPECT_EQ(got[i].strategy, expected[i].strategy) << "step " << i;
      EXPECT_EQ(got[i].mode, expected[i].mode) << "step " << i;
      EXPECT_EQ(got[i].parameters, expected[i].parameters) << "step " << i;
    }
    EXPECT_EQ(resumed.StateToJson(), whole.StateToJson());
    for (const PairInterest& p : whole.Interests())
      EXPECT_EQ(resumed.Interest(p.task, p.strategy), p.interest);
  }
  std::filesystem::remove_all(dir);
}

TEST(LearnerTest, StateWithAPendingChoiceRoundTrips) {
  const std::vector<std::string> tasks = {"a", "b"};
  CuriosityLearner a(ConfigWithSpaces(), tasks, Rng(3));
  SyntheticWorld world(2, 3, [](int, int, int p, int) { return 0.1 * p; });
  RunSteps(a, world, 10);
  Choice pending = a.Choose();
  CuriosityLearner b(ConfigWithSpaces(), tasks, Rng(4));
  b.StateFromJson(nlohmann::json::parse(a.StateToJson().dump()));
  ASSERT_TRUE(b.pending().has_value());
  EXPECT_EQ(b.pending()->task, pending.task);
  EXPECT_EQ(b.pending()->parameters, pending.parameters);
  a.Report(pending.task, pending.strategy, 0.5);
  b.Report(pending.task, pending.strategy, 0.5);
  EXPECT_EQ(a.StateToJson(), b.StateToJson());
}

TEST(LearnerTest, LoadRejectsAnotherSetupAndLeavesTheLearnerUnchanged) {
  const std::filesystem::path dir =
      std::filesystem::path(testing::TempDir()) / "curiosity_load_test";
  std::filesystem::remove_all(dir);
  CuriosityLearner a(CuriosityConfig{}, {"a", "b"}, Rng(3));
  SyntheticWorld world(2, 3, [](int, int, int p, int) { return 0.1 * p; });
  RunSteps(a, world, 20);
  a.SaveState(dir / "state.json");

  CuriosityLearner other_tasks(CuriosityConfig{}, {"a", "c"}, Rng(3));
  EXPECT_THROW(other_tasks.LoadState(dir / "state.json"), Error);
  CuriosityConfig config;
  config.window = 6;
  CuriosityLearner other_config(config, {"a", "b"}, Rng(3));
  EXPECT_THROW(other_config.LoadState(dir / "state.json"), Error);
  EXPECT_EQ(other_config.steps(), 0);

  CuriosityLearner b(CuriosityConfig{}, {"a", "b"}, Rng(3));
  RunSteps(b, world, 5);
  const nlohmann::json before = b.StateToJson();
  nlohmann::json broken = a.StateToJson();
  broken["pairs"][3]["competences"].push_back(1.0);  // steps no longer match
  EXPECT_THROW(b.StateFromJson(broken), Error);
  broken = a.StateToJson();
  broken["select_rng"] = "not a state";
  EXPECT_THROW(b.StateFromJson(broken), Error);
  broken = a.StateToJson();
  broken.erase("pending");
  EXPECT_THROW(b.StateFromJson(broken), Error);
  EXPECT_EQ(b.StateToJson(), before);

  WriteFileAtomic(dir / "garbage.json", "{ not json");
  EXPECT_THROW(b.LoadState(dir / "garbage.json"), Error);
  EXPECT_THROW(b.LoadState(dir / "absent.json"), Error);
  std::filesystem::remove_all(dir);
}

TEST(LearnerTest, EnforcesTheChooseReportProtocol) {
  CuriosityLearner learner(CuriosityConfig{}, {"a", "b"}, Rng(1));
  EXPECT_THROW(learner.Report(0, 0, 0.0), Error);  // nothing chosen
  Choice c = learner.Choose();
  EXPECT_THROW(learner.Choose(), Error);  // not reported yet
  EXPECT_THROW(learner.Report(1 - c.task, c.strategy, 0.0), Error);
  EXPECT_THROW(learner.Report(c.task, c.strategy, std::numeric_limits<double>::quiet_NaN()), Error);
  EXPECT_THROW(learner.Report(5, 0, 0.0), Error);
  learner.Report(c.task, c.strategy, 0.0);
  EXPECT_EQ(learner.steps(), 1);
  EXPECT_FALSE(learner.pending().has_value());
}

TEST(LearnerTest, NamesAndIndices) {
  CuriosityLearner learner(CuriosityConfig{}, {"gray_dog", "cubes"}, Rng(1));
  EXPECT_EQ(learner.num_tasks(), 2);
  EXPECT_EQ(learner.num_strategies(), 3);
  EXPECT_EQ(learner.TaskIndex("cubes"), 1);
  EXPECT_EQ(learner.StrategyIndex("ask_human"), 2);
  EXPECT_EQ(learner.task_name(0), "gray_dog");
  EXPECT_EQ(learner.strategy_name(1), "take_lift_throw");
  EXPECT_THROW(learner.TaskIndex("cow"), Error);
  EXPECT_THROW(learner.StrategyIndex("rotate"), Error);
  EXPECT_THROW(learner.task_name(2), Error);
  EXPECT_THROW(CuriosityLearner(CuriosityConfig{}, {}, Rng(1)), Error);
  EXPECT_THROW(CuriosityLearner(CuriosityConfig{}, {"a", "a"}, Rng(1)), Error);
  CuriosityConfig bad;
  bad.window = 3;
  EXPECT_THROW(CuriosityLearner(bad, {"a"}, Rng(1)), Error);
  EXPECT_STREQ(ChoiceModeName(ChoiceMode::kProportional), "proportional");
}

}  // namespace
}  // namespace macsi::curiosity
