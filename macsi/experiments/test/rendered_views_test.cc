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

}  // namespace
}  // namespace macsi::experiments
