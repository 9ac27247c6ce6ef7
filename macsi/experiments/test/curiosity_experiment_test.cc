// Smoke runs of experiment III-B: determinism, varying competences, resume == uninterrupted.
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/experiments/design.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "macsi/caregiver/evaluation_database.h"
#include "macsi/common/file_io.h"
#include "macsi/curiosity/competence.h"
#include "macsi/experiments/evaluation/evaluation_set.h"

namespace macsi::experiments {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class CuriosityExperimentTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("macsi_curiosity_test_" + std::to_string(::getpid())));
    fs::remove_all(*root_);
    caregiver::EvaluationDatabaseConfig db;
    db.images = 5;
    db.seed = 3;
    caregiver::RecordEvaluationDatabase(db, sim::LoadDefaultCatalogue(), *root_ / "evaldb");
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }

  static CuriosityExperimentConfig Config(int steps) {
    CuriosityExperimentConfig c;
    c.curiosity.strategies = CuriosityExperimentConfig::DefaultStrategies();
    c.steps = steps;
    c.eval_every = 2;
    c.seed = 5;
    c.objects = {"gray_dog", "yellow_car"};  // objects come back within a few steps
    c.evaldb = (*root_ / "evaldb").string();
    return c;
  }

  static json Run(const CuriosityExperimentConfig& c, const std::string& name, bool resume = false) {
    const appearance::AppearanceModel extractor(c.appearance);
    const EvaluationSet set(c.evaldb, extractor, c.still, HomeHandPositions(c.body));
    CuriosityRunOptions o;
    o.out = *root_ / name;
    o.resume = resume;
    o.progress = false;
    o.plots = false;
    o.evaluator = [&set, &c](const appearance::AppearanceModel& m) { return EvaluationJson(set.Evaluate(m), c.objects); };
    RunCuriosityExperiment(c, o);
    json r = json::parse(ReadFile(o.out / "result.json"));
    r["summary"].erase("wall_s");
    return r;
  }

  static fs::path* root_;
};

fs::path* CuriosityExperimentTest::root_ = nullptr;

TEST(CuriosityExperimentConfigTest, CompetenceLikelihoodIsProbabilityOrCosine) {
  EXPECT_EQ(CuriosityExperimentConfig{}.competence_likelihood, "probability");
  const CuriosityExperimentConfig c = ReadCuriosityExperimentConfigText("competence_likelihood: cosine\n", "test");
  EXPECT_EQ(c.competence_likelihood, "cosine");
  EXPECT_EQ(ToJson(c)["competence_likelihood"], "cosine");
  EXPECT_THROW(ReadCuriosityExperimentConfigText("competence_likelihood: votes\n", "test").Validate(), Error);
}

TEST(CuriosityExperimentConfigTest, CompetenceOfAnUnknownAnswerIsC1OrRanked) {
  EXPECT_EQ(CuriosityExperimentConfig{}.competence_unknown, "c1");
  const CuriosityExperimentConfig c = ReadCuriosityExperimentConfigText("competence_unknown: ranked\n", "test");
  EXPECT_EQ(c.competence_unknown, "ranked");
  EXPECT_EQ(ToJson(c)["competence_unknown"], "ranked");
  EXPECT_THROW(ReadCuriosityExperimentConfigText("competence_unknown: zero\n", "test").Validate(), Error);
}

// A strategies list without a parameter the loop reads is refused when the config is read, not
// at the first step that chooses the strategy.
TEST(CuriosityExperimentConfigTest, StrategiesMustCarryTheParametersTheLoopReads) {
  const std::string head =
      "curiosity:\n  strategies:\n"
      "    - {name: push, cost: 1, parameters: {continuous: [{name: stroke, min: 0.04, max: 0.12}, "
      "{name: push_level, min: 0.4, max: 1.1}], discrete: [{name: side, values: [left, right]}]}}\n"
      "    - {name: ask_human, cost: 2, parameters: {discrete: [{name: request, values: [show]}]}}\n";
  const std::string with_tilt =
      "    - {name: take_lift_throw, cost: 1.5, parameters: {continuous: [{name: drop_height, min: 0.06, max: 0.2}, "
      "{name: release_tilt, min: 0, max: 1.4}]}}\n";
  const std::string without_tilt =
      "    - {name: take_lift_throw, cost: 1.5, parameters: {continuous: [{name: drop_height, min: 0.06, max: 0.2}]}}\n";
  EXPECT_NO_THROW(ReadCuriosityExperimentConfigText(head + with_tilt, "test").Validate());
  try {
    ReadCuriosityExperimentConfigText(head + without_tilt, "test").Validate();
    ADD_FAILURE() << "a throw without release_tilt was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("'take_lift_throw' needs a parameter 'release_tilt'"), std::string::npos) << e.what();
  }
}

// The experiment's own new-view likelihood survives an appearance map that does not set it, and
// a map that sets it wins.
TEST(CuriosityExperimentConfigTest, AppearanceMapStartsFromTheExperimentsDefaults) {
  const double own = CuriosityExperimentConfig::DefaultAppearance().recognition.new_view_likelihood;
  EXPECT_EQ(CuriosityExperimentConfig{}.appearance.recognition.new_view_likelihood, own);
  EXPECT_NE(own, appearance::AppearanceConfig{}.recognition.new_view_likelihood);
  const CuriosityExperimentConfig a =
      ReadCuriosityExperimentConfigText("appearance:\n  crop:\n    size_px: 96\n", "test a");
  EXPECT_EQ(a.appearance.crop.size_px, 96);
  EXPECT_EQ(a.appearance.recognition.new_view_likelihood, own);
  const CuriosityExperimentConfig b =
      ReadCuriosityExperimentConfigText("appearance:\n  recognition:\n    new_view_likelihood: 0.3\n", "test b");
  EXPECT_EQ(b.appearance.recognition.new_view_likelihood, 0.3);
}

TEST_F(CuriosityExperimentTest, SameSeedSameResultsAndCompetencesVary) {
  const json a = Run(Config(4), "a");
  const json b = Run(Config(4), "b");
  EXPECT_EQ(a, b);
  ASSERT_EQ(a["steps"].size(), 4u);
  std::set<double> competences;
  for (const auto& s : a["steps"]) competences.insert(s["competence"].get<double>());
  EXPECT_GT(competences.size(), 1u) << "competence is constant over the steps";
  // the competence is Appendix A's over the logged ranked views, p = each view's probability
  // (the default competence_likelihood)
  // an "unknown" answer (best view under the unknown likelihood) gives c1 (the default
  // competence_unknown), its ranked views logged all the same
  int recognised = 0;
  for (const auto& s : a["steps"]) {
    if (!s.contains("recognition") || s["recognition"].empty()) continue;
    if (s["recognition_unknown"].get<bool>()) {
      EXPECT_EQ(s["competence"].get<double>(), -1.0) << s.dump();
      continue;
    }
    ++recognised;
    std::vector<curiosity::RankedLabel> ranked;
    for (size_t i = 0; i < s["recognition"].size() && i < 2; ++i) {
      const json& v = s["recognition"][i];
      ranked.push_back({v["label"].get<std::string>(), v["probability"].get<double>(), v["views"].get<int>()});
    }
    EXPECT_DOUBLE_EQ(s["competence"].get<double>(), curiosity::Competence(ranked, s["object"].get<std::string>(), -1.0).value)
        << s.dump();
  }
  EXPECT_GT(recognised, 0) << "no step recognised anything at post";
  EXPECT_EQ(a["evaluations"].size(), 3u);  // before the first step, after 2 and 4
  // the closed set takes the best entity even under the unknown threshold: it agrees with every
  // prediction made and counts at least as many right
  for (const auto& e : a["evaluations"]) {
    ASSERT_EQ(e["closest"].size(), e["predicted"].size());
    ASSERT_EQ(e["likelihood"].size(), e["predicted"].size());
    EXPECT_GE(e["closed_set_correct"].get<int>(), e["correct"].get<int>());
    for (size_t i = 0; i < e["predicted"].size(); ++i) {
      if (!e["predicted"][i].get<std::string>().empty()) {
        EXPECT_EQ(e["closest"][i], e["predicted"][i]);
      }
      EXPECT_GE(e["likelihood"][i].get<double>(), 0.0);
      EXPECT_LE(e["likelihood"][i].get<double>(), 1.0);
    }
  }
  EXPECT_EQ(a["summary"]["final_closed_set_correct"], a["evaluations"].back()["closed_set_correct"]);
  EXPECT_TRUE(fs::exists(*root_ / "a" / "timeline.csv"));
  EXPECT_TRUE(fs::exists(*root_ / "a" / "report.md"));
}

TEST_F(CuriosityExperimentTest, ResumedRunEqualsUninterruptedRun) {
  const json whole = Run(Config(4), "whole");
  Run(Config(2), "split");
  const json resumed = Run(Config(4), "split", /*resume=*/true);
  EXPECT_EQ(whole["steps"], resumed["steps"]);
  EXPECT_EQ(whole["evaluations"], resumed["evaluations"]);
  EXPECT_EQ(whole["summary"], resumed["summary"]);
}

TEST_F(CuriosityExperimentTest, DesignAggregatesRunsIntoPairedDifferences) {
  for (const char* strategy : {"sgim", "random"}) {
    CuriosityExperimentConfig c = Config(2);
    c.strategy = strategy;
    Run(c, std::string("design/") + strategy + "_unbiased/seed_5");
  }
  const json agg = AggregateCuriosityDesign(*root_ / "design");
  ASSERT_TRUE(agg["conditions"].contains("sgim_unbiased"));
  ASSERT_TRUE(agg["conditions"].contains("random_unbiased"));
  EXPECT_EQ(agg["conditions"]["sgim_unbiased"]["seeds"], 1);
  EXPECT_TRUE(agg["conditions"]["sgim_unbiased"]["final_f_measure"].contains("gray_dog"));
  EXPECT_EQ(agg["paired"]["sgim_minus_random_final_unbiased"]["n"], 1);
  EXPECT_EQ(agg["paired"]["sgim_minus_random_curve_unbiased"]["n"], 1);
  EXPECT_TRUE(agg["paired"]["sgim_minus_random_final_biased"].is_null());
  // per evaluation (steps 0 and 2): the last is the final difference
  const json& over_time = agg["paired_over_time"]["sgim_minus_random_unbiased"];
  ASSERT_EQ(over_time.size(), 2u);
  EXPECT_EQ(over_time[0]["step"], 0);
  EXPECT_EQ(over_time[0]["mean"], 0.0);  // before any step both know nothing
  EXPECT_EQ(over_time[1]["step"], 2);
  EXPECT_EQ(over_time[1]["mean"], agg["paired"]["sgim_minus_random_final_unbiased"]["mean"]);
  EXPECT_FALSE(agg["paired_over_time"].contains("sgim_minus_random_biased"));
  EXPECT_TRUE(fs::exists(*root_ / "design" / "report.md"));
}

TEST_F(CuriosityExperimentTest, ExistingRunNeedsResume) {
  Run(Config(1), "once");
  EXPECT_THROW(Run(Config(1), "once"), Error);
}

}  // namespace
}  // namespace macsi::experiments
