// The appearance module on rendered objects cut out by the robot's own perception: the five
// objects of experiment III-B learned from 10 views each are recognised in new views.
#include "macsi/experiments/rendered_views.h"

#include <gtest/gtest.h>

#include "macsi/body/mujoco_body.h"
#include "macsi/common/error.h"
#include "macsi/experiments/curiosity_experiment.h"
#include "macsi/sim/catalogue.h"

namespace macsi::experiments {
namespace {

TEST(RenderedViewsTest, TheFiveObjectsAreRecognisedInNewViews) {
  const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
  RenderedViewsConfig config;
  config.train = 10;
  config.test = 4;  // `macsi bench appearance-sim` runs 10 (accuracy 0.98 there)
  config.seed = 11;
  const RenderedViews views =
      RenderObjectViews(catalogue, sim::ExperimentIIIBObjects(), config, HomeHandPositions(body::MujocoBodyConfig{}));
  ASSERT_EQ(views.samples.size(), 5u * 14u);
  const appearance::BenchResult r =
      appearance::RunBench(views.samples, sim::ExperimentIIIBObjects(), appearance::AppearanceConfig{});
  EXPECT_EQ(r.test_images, 20);
  EXPECT_GE(r.accuracy, 0.85);
  EXPECT_THROW(RenderObjectViews(catalogue, {"unicorn"}, config, {}), Error);
}

TEST(ViewStabilityTest, AViewMatchesItsOwnPoseBetterThanAnotherSideAndTheRunRepeats) {
  const sim::ObjectCatalogue catalogue = sim::ObjectCatalogue::LoadToys(sim::DefaultAssetDir());
  ViewStabilityConfig config;
  config.bases = 2;
  config.moves_m = {0.02};
  config.turns_deg = {30};
  const auto hands = HomeHandPositions(body::MujocoBodyConfig{});
  const nlohmann::json j = MeasureViewStability(catalogue, {"red_bear"}, config, hands, appearance::AppearanceConfig{});
  ASSERT_EQ(j.at("changes").size(), 4u);
  EXPECT_EQ(j["changes"][0]["change"], "again");
  EXPECT_EQ(j["changes"][1]["change"], "moved_20mm");
  EXPECT_EQ(j["changes"][2]["change"], "turned_30deg");
  EXPECT_EQ(j["changes"][3]["change"], "other_side");
  for (const auto& c : j["changes"]) {
    EXPECT_EQ(c["n"], 2) << c.dump();  // the bear has two resting sides: one other side per base
    EXPECT_GE(c["q1"].get<double>(), 0.0);
    EXPECT_LE(c["q3"].get<double>(), 1.0);
  }
  EXPECT_GT(j["changes"][0]["median"].get<double>(), j["changes"][3]["median"].get<double>());
  // per resting side of the base pose: every learned base counted once, on a side of the bear
  int bases = 0;
  for (const auto& [side, js] : j.at("per_side").at("red_bear").items()) {
    EXPECT_TRUE(side == "sitting" || side == "on_front") << side;
    bases += js.at("bases").get<int>();
    EXPECT_TRUE(js.contains("again")) << js.dump();
  }
  EXPECT_EQ(bases, 2);
  EXPECT_EQ(j, MeasureViewStability(catalogue, {"red_bear"}, config, hands, appearance::AppearanceConfig{}));
  config.bases = 0;
  EXPECT_THROW(MeasureViewStability(catalogue, {"red_bear"}, config, hands, {}), Error);
  config.bases = 1;
  EXPECT_THROW(MeasureViewStability(catalogue, {"unicorn"}, config, hands, {}), Error);
}

}  // namespace
}  // namespace macsi::experiments
