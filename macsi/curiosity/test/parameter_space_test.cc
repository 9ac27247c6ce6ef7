#include "macsi/curiosity/parameter_space.h"

#include <cmath>
#include <map>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "macsi/common/error.h"
#include "macsi/common/yaml_reader.h"

namespace macsi::curiosity {
namespace {

ParameterSpace PushSpace() {
  ParameterSpace s;
  s.continuous = {{"stroke", 0.05, 0.20}, {"offset", -0.02, 0.02}};
  s.discrete = {{"side", {"left", "right"}}};
  return s;
}

TEST(ParameterSpaceTest, ValidateRejectsBadSpaces) {
  EXPECT_NO_THROW(PushSpace().Validate("push"));
  ParameterSpace s = PushSpace();
  s.continuous[1].name = "stroke";
  EXPECT_THROW(s.Validate("push"), Error);
  s = PushSpace();
  s.discrete[0].name = "stroke";
  EXPECT_THROW(s.Validate("push"), Error);
  s = PushSpace();
  s.continuous[0].min = 0.3;
  EXPECT_THROW(s.Validate("push"), Error);
  s = PushSpace();
  s.continuous[0].max = std::nan("");
  EXPECT_THROW(s.Validate("push"), Error);
  s = PushSpace();
  s.discrete[0].values.clear();
  EXPECT_THROW(s.Validate("push"), Error);
  s = PushSpace();
  s.discrete[0].values = {"left", "left"};
  EXPECT_THROW(s.Validate("push"), Error);
  s = PushSpace();
  s.continuous[0].name = "";
  EXPECT_THROW(s.Validate("push"), Error);
}

TEST(ParameterSpaceTest, UniformSamplesCoverTheSpaceDeterministically) {
  const ParameterSpace space = PushSpace();
  Rng a(3), b(3);
  std::map<std::string, int> sides;
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 2000; ++i) {
    ParameterSample s = SampleUniform(space, a);
    EXPECT_EQ(s, SampleUniform(space, b));
    const double stroke = s.Continuous("stroke");
    EXPECT_GE(stroke, 0.05);
    EXPECT_LE(stroke, 0.20);
    EXPECT_GE(s.Continuous("offset"), -0.02);
    EXPECT_LE(s.Continuous("offset"), 0.02);
    lo = std::min(lo, stroke);
    hi = std::max(hi, stroke);
    ++sides[s.Discrete("side")];
  }
  EXPECT_LT(lo, 0.06);
  EXPECT_GT(hi, 0.19);
  EXPECT_NEAR(sides["left"] / 2000.0, 0.5, 0.05);
  EXPECT_NEAR(sides["right"] / 2000.0, 0.5, 0.05);
}

TEST(ParameterSpaceTest, SampleAccessorsRejectUnknownNames) {
  Rng rng(1);
  ParameterSample s = SampleUniform(PushSpace(), rng);
  EXPECT_THROW(s.Continuous("height"), Error);
  EXPECT_THROW(s.Discrete("stroke"), Error);
}

TEST(ParameterSpaceTest, HasFindsContinuousAndDiscreteNames) {
  const ParameterSpace s = PushSpace();
  EXPECT_TRUE(s.Has("stroke"));
  EXPECT_TRUE(s.Has("side"));
  EXPECT_FALSE(s.Has("height"));
  EXPECT_FALSE(ParameterSpace{}.Has("stroke"));
}

TEST(ParameterSpaceTest, NearSamplesStayInRangeAndCloseToTheCentre) {
  const ParameterSpace space = PushSpace();
  ParameterSample centre;
  centre.continuous = {{"stroke", 0.20}, {"offset", 0.0}};
  centre.discrete = {{"side", "right"}};
  LocalExplorationConfig cfg;
  cfg.perturbation = 0.05;
  cfg.discrete_resample = 0.0;
  Rng rng(5);
  double mean_stroke = 0.0;
  for (int i = 0; i < 1000; ++i) {
    ParameterSample s = SampleNear(space, centre, cfg, rng);
    EXPECT_GE(s.Continuous("stroke"), 0.05);
    EXPECT_LE(s.Continuous("stroke"), 0.20);  // reflected at the upper bound
    EXPECT_EQ(s.Discrete("side"), "right");
    mean_stroke += s.Continuous("stroke") / 1000;
  }
  EXPECT_NEAR(mean_stroke, 0.20 - 0.05 * 0.15 * std::sqrt(2.0 / M_PI), 0.002);

  // a huge perturbation still lands inside the range; no perturbation returns the centre
  cfg.perturbation = 50.0;
  for (int i = 0; i < 200; ++i) {
    ParameterSample s = SampleNear(space, centre, cfg, rng);
    EXPECT_GE(s.Continuous("offset"), -0.02);
    EXPECT_LE(s.Continuous("offset"), 0.02);
  }
  cfg.perturbation = 0.0;
  EXPECT_EQ(SampleNear(space, centre, cfg, rng), centre);

  ParameterSample wrong = centre;
  wrong.discrete["side"] = "top";
  EXPECT_THROW(SampleNear(space, wrong, cfg, rng), Error);
}

TEST(ParameterSpaceTest, SamplerFavoursEpisodesThatProducedProgress) {
  const ParameterSpace space = PushSpace();
  ParameterSample a, b;
  a.continuous = {{"stroke", 0.06}, {"offset", 0.0}};
  a.discrete = {{"side", "left"}};
  b.continuous = {{"stroke", 0.19}, {"offset", 0.0}};
  b.discrete = {{"side", "right"}};
  std::vector<ParameterEpisode> past = {{a, 3.0}, {b, 1.0}, {b, 0.0}};
  LocalExplorationConfig cfg;
  cfg.share = 1.0;
  cfg.perturbation = 0.0;
  cfg.discrete_resample = 0.0;
  Rng rng(11);
  int near_a = 0, near_b = 0;
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    ParameterSample s = SampleParameters(space, past, cfg, rng);
    near_a += s == a;
    near_b += s == b;
  }
  EXPECT_EQ(near_a + near_b, n);
  EXPECT_NEAR(near_a / double(n), 0.75, 0.03);  // progress 3 : 1

  // with share 0.25 about a quarter of the samples repeat a past episode
  cfg.share = 0.25;
  int repeats = 0;
  for (int i = 0; i < n; ++i) {
    ParameterSample s = SampleParameters(space, past, cfg, rng);
    repeats += (s == a || s == b);
  }
  EXPECT_NEAR(repeats / double(n), 0.25, 0.03);
}

TEST(ParameterSpaceTest, SamplerIsUniformWithoutProgress) {
  const ParameterSpace space = PushSpace();
  ParameterSample a;
  a.continuous = {{"stroke", 0.06}, {"offset", 0.0}};
  a.discrete = {{"side", "left"}};
  std::vector<ParameterEpisode> past = {{a, 0.0}, {a, 0.0}};
  LocalExplorationConfig cfg;
  cfg.share = 1.0;
  cfg.perturbation = 0.0;
  Rng r1(2), r2(2);
  for (int i = 0; i < 100; ++i)
    EXPECT_EQ(SampleParameters(space, past, cfg, r1), SampleUniform(space, r2));
}

TEST(ParameterSpaceTest, EmptySpaceDrawsNothing) {
  Rng rng(9), copy(9);
  ParameterSample s = SampleParameters(ParameterSpace{}, {}, LocalExplorationConfig{}, rng);
  EXPECT_TRUE(s.continuous.empty());
  EXPECT_TRUE(s.discrete.empty());
  EXPECT_TRUE(rng == copy);
}

TEST(ParameterSpaceTest, JsonRoundTripIsExact) {
  Rng rng(4);
  ParameterSample s = SampleUniform(PushSpace(), rng);
  const std::string text = ToJson(s).dump();
  EXPECT_EQ(ParameterSampleFromJson(nlohmann::json::parse(text)), s);
  EXPECT_THROW(ParameterSampleFromJson(nlohmann::json::parse(R"({"continuous": {}})")), Error);
  EXPECT_THROW(ParameterSampleFromJson(
                   nlohmann::json::parse(R"({"continuous": {"a": "x"}, "discrete": {}})")),
               Error);
  EXPECT_THROW(ParameterSampleFromJson(nlohmann::json::parse("[1, 2]")), Error);
}

TEST(ParameterSpaceTest, ReadsYamlAndRejectsUnknownKeys) {
  ParameterSpace s;
  YamlReader r(LoadYamlString(R"(
continuous:
  - {name: height, min: 0.05, max: 0.15}
discrete:
  - {name: change, values: [flip, rotate, translate]}
)", "space.yaml"), "space.yaml");
  s.Read(r);
  ASSERT_EQ(s.continuous.size(), 1u);
  EXPECT_EQ(s.continuous[0].name, "height");
  EXPECT_DOUBLE_EQ(s.continuous[0].max, 0.15);
  ASSERT_EQ(s.discrete.size(), 1u);
  EXPECT_EQ(s.discrete[0].values, (std::vector<std::string>{"flip", "rotate", "translate"}));

  ParameterSpace t;
  YamlReader bad(LoadYamlString("continuous: [{name: h, min: 0, max: 1, step: 2}]", "x"), "x");
  EXPECT_THROW(t.Read(bad), Error);
  YamlReader bad2(LoadYamlString("contiuous: []", "x"), "x");
  EXPECT_THROW(t.Read(bad2), Error);
  YamlReader bad3(LoadYamlString("continuous: [{name: h, min: 2, max: 1}]", "x"), "x");
  EXPECT_THROW(t.Read(bad3), Error);
}

TEST(LocalExplorationConfigTest, ValidatesAndReads) {
  LocalExplorationConfig c;
  EXPECT_NO_THROW(c.Validate("local"));
  YamlReader r(LoadYamlString("{share: 0.5, perturbation: 0.2, discrete_resample: 0}", "x"), "x");
  c.Read(r);
  EXPECT_DOUBLE_EQ(c.share, 0.5);
  EXPECT_DOUBLE_EQ(c.perturbation, 0.2);
  EXPECT_DOUBLE_EQ(c.discrete_resample, 0.0);
  c.share = 1.5;
  EXPECT_THROW(c.Validate("local"), Error);
  c = {};
  c.perturbation = -1;
  EXPECT_THROW(c.Validate("local"), Error);
  YamlReader bad(LoadYamlString("{shares: 0.5}", "x"), "x");
  EXPECT_THROW(c.Read(bad), Error);
}

}  // namespace
}  // namespace macsi::curiosity
