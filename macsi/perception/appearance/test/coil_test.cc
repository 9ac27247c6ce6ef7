// COIL-20 with the standard protocol (8 training views per object, 45 degrees apart, learned one
// object at a time; every other view tested). The full figures (K = 4, 9, 18, the angular curve,
// timings) come from `macsi objects bench`; this test guards the K = 9 accuracy and checks that
// the whole evaluation leaves the model byte-identical.
#include <gtest/gtest.h>

#include "macsi/perception/appearance/appearance_model.h"
#include "macsi/perception/appearance/object_dataset.h"
#include "macsi/perception/appearance/test/test_images.h"

namespace macsi::appearance {
namespace {

TEST(CoilTest, EightViewsPerObjectBeatTheBaselinesAndEvaluationLeavesNoTrace) {
  const auto dir = testing::CoilDir();
  if (!dir) GTEST_SKIP() << "COIL-20 not found under " << testing::SharedDataDir() << " (set MACSI_SHARED_DATA)";
  const ObjectDataset ds = ListObjectDataset(*dir, DatasetLayout::kCoil, 9);
  ASSERT_EQ(ds.labels.size(), 20u);
  AppearanceModel model;
  for (const DatasetImage& img : ds.images) {
    if (!img.train) continue;
    cv::Mat bgr, mask;
    ReadDatasetImage(img, ds.layout, &bgr, &mask);
    model.Learn({bgr, mask, {}}, img.label);
  }
  const std::string before = model.Serialize();
  int right = 0, total = 0;
  for (const DatasetImage& img : ds.images) {
    if (img.train) continue;
    cv::Mat bgr, mask;
    ReadDatasetImage(img, ds.layout, &bgr, &mask);
    right += model.Recognize({bgr, mask, {}}).BestLabel() == img.label;
    ++total;
  }
  EXPECT_EQ(total, 20 * 64);
  const double accuracy = static_cast<double>(right) / total;
  std::printf("COIL-20, 8 training views per object: accuracy %.4f (%d/%d), %d views, %u keypoint words\n",
              accuracy, right, total, model.Stats().views, model.Stats().keypoint_words);
  EXPECT_GE(accuracy, 0.985);
  // the words/descriptors ratio shows real quantisation
  EXPECT_LT(model.Stats().keypoint_word_ratio(), 0.7);
  EXPECT_TRUE(model.Serialize() == before) << "recognition changed the model";
}

}  // namespace
}  // namespace macsi::appearance
