#include "macsi/curiosity/curiosity_config.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::curiosity {
namespace {

CuriosityConfig ReadConfig(const std::string& yaml) {
  CuriosityConfig c;
  YamlReader r(LoadYamlString(yaml, "curiosity.yaml"), "curiosity.yaml");
  c.Read(r);
  return c;
}

TEST(CuriosityConfigTest, DefaultsAreValidAndAskingCostsMost) {
  CuriosityConfig c;
  EXPECT_NO_THROW(c.Validate());
  EXPECT_EQ(c.selection, SelectionRule::kSgimActs);
  EXPECT_DOUBLE_EQ(c.c1, -1.0);
  EXPECT_EQ(c.window, 4);
  ASSERT_EQ(c.strategies.size(), 3u);
  EXPECT_EQ(c.strategies[0].name, "push");
  EXPECT_EQ(c.strategies[1].name, "take_lift_throw");
  EXPECT_EQ(c.strategies[2].name, "ask_human");
  EXPECT_LT(c.strategies[0].cost, c.strategies[1].cost);
  EXPECT_LT(c.strategies[1].cost, c.strategies[2].cost);
  EXPECT_GT(c.greedy_share, 0.5);  // "mostly the pair of highest interest"
  EXPECT_GT(c.uniform_share, 0.0);
  EXPECT_DOUBLE_EQ(c.greedy_share + c.proportional_share + c.uniform_share, 1.0);
}

TEST(CuriosityConfigTest, ReadsEveryKey) {
  CuriosityConfig c = ReadConfig(R"(
selection: random
c1: -2
window: 6
warmup_samples: 2
small_sample: window
greedy_share: 0.5
proportional_share: 0.3
uniform_share: 0.2
strategies:
  - name: push
    cost: 1
    parameters:
      continuous: [{name: stroke, min: 0.05, max: 0.2}]
      discrete: [{name: side, values: [left, right]}]
  - name: ask_human
    cost: 3
local_exploration: {share: 0.1, perturbation: 0.3, discrete_resample: 0.5}
)");
  EXPECT_EQ(c.selection, SelectionRule::kRandom);
  EXPECT_DOUBLE_EQ(c.c1, -2.0);
  EXPECT_EQ(c.window, 6);
  EXPECT_EQ(c.warmup_samples, 2);
  EXPECT_EQ(c.small_sample, SmallSampleRule::kWindow);
  EXPECT_DOUBLE_EQ(c.greedy_share, 0.5);
  EXPECT_DOUBLE_EQ(c.proportional_share, 0.3);
  EXPECT_DOUBLE_EQ(c.uniform_share, 0.2);
  ASSERT_EQ(c.strategies.size(), 2u);
  EXPECT_EQ(c.strategies[0].parameters.continuous.size(), 1u);
  EXPECT_EQ(c.strategies[0].parameters.discrete[0].values.size(), 2u);
  EXPECT_EQ(c.strategies[1].name, "ask_human");
  EXPECT_DOUBLE_EQ(c.strategies[1].cost, 3.0);
  EXPECT_TRUE(c.strategies[1].parameters.empty());
  EXPECT_DOUBLE_EQ(c.local_exploration.share, 0.1);
  EXPECT_DOUBLE_EQ(c.local_exploration.discrete_resample, 0.5);
}

TEST(CuriosityConfigTest, AbsentKeysKeepDefaults) {
  CuriosityConfig c = ReadConfig("window: 2\n");
  EXPECT_EQ(c.window, 2);
  EXPECT_EQ(c.strategies.size(), 3u);
  EXPECT_DOUBLE_EQ(c.greedy_share, CuriosityConfig{}.greedy_share);
  EXPECT_EQ(ReadConfig("{}").window, 4);
}

TEST(CuriosityConfigTest, RejectsUnknownKeysAtEveryLevel) {
  EXPECT_THROW(ReadConfig("windw: 4\n"), Error);
  EXPECT_THROW(ReadConfig("strategies: [{name: push, cots: 1}]\n"), Error);
  EXPECT_THROW(ReadConfig("strategies: [{name: push, parameters: {continous: []}}]\n"), Error);
  EXPECT_THROW(ReadConfig("local_exploration: {shar: 0.1}\n"), Error);
  EXPECT_THROW(ReadConfig("strategies: [{cost: 1}]\n"), Error);  // name required
}

TEST(CuriosityConfigTest, RejectsInvalidValues) {
  EXPECT_THROW(ReadConfig("selection: greedy\n"), Error);
  EXPECT_THROW(ReadConfig("window: 3\n"), Error);
  EXPECT_THROW(ReadConfig("window: 0\n"), Error);
  EXPECT_THROW(ReadConfig("window: four\n"), Error);
  EXPECT_THROW(ReadConfig("warmup_samples: -1\n"), Error);
  EXPECT_THROW(ReadConfig("small_sample: shrink\n"), Error);
  EXPECT_THROW(ReadConfig("greedy_share: 0.9\n"), Error);  // shares no longer sum to 1
  EXPECT_THROW(ReadConfig("{greedy_share: 1.2, proportional_share: 0, uniform_share: -0.2}"), Error);
  EXPECT_THROW(ReadConfig("strategies: [{name: push, cost: 0}]\n"), Error);
  EXPECT_THROW(ReadConfig("strategies: [{name: push}, {name: push}]\n"), Error);
  EXPECT_THROW(ReadConfig("strategies: []\n"), Error);
  try {
    ReadConfig("window: 5\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("curiosity.yaml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("window"), std::string::npos) << e.what();
  }
}

TEST(CuriosityConfigTest, JsonHoldsTheResolvedConfig) {
  CuriosityConfig c;
  c.strategies[0].parameters.continuous = {{"stroke", 0.05, 0.2}};
  nlohmann::json j = ToJson(c);
  EXPECT_EQ(j["selection"], "sgim");
  EXPECT_EQ(j["window"], 4);
  EXPECT_EQ(j["small_sample"], SmallSampleRuleName(c.small_sample));
  EXPECT_EQ(j["strategies"][2]["name"], "ask_human");
  EXPECT_EQ(j["strategies"][2]["cost"], 2.0);
  EXPECT_EQ(j["strategies"][0]["parameters"]["continuous"][0]["max"], 0.2);
  EXPECT_EQ(j["local_exploration"]["share"], c.local_exploration.share);
}

}  // namespace
}  // namespace macsi::curiosity
