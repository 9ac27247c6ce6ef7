// Double-check recognition and hand-connected learning on composites of an object held by a
// (synthetic) hand: COIL-20 objects when the shared data is present, synthetic ones otherwise.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "macsi/perception/appearance/appearance_model.h"
#include "macsi/perception/appearance/object_dataset.h"
#include "macsi/perception/appearance/test/test_images.h"

namespace macsi::appearance {
namespace {

using testing::Compose;
using testing::Composite;
using testing::MakeSyntheticHand;
using testing::MakeSyntheticObject;
using testing::SyntheticObject;
using testing::WarpObject;

constexpr int kObjects = 6;

// View a of object i (COIL: objI__A.png with its background mask; else a warp of a synthetic one).
SyntheticObject ObjectView(int i, int a) {
  if (const auto dir = testing::CoilDir()) {
    SyntheticObject o;
    const std::string file = (*dir / ("obj" + std::to_string(i + 1) + "__" + std::to_string(a) + ".png")).string();
    cv::Mat grey = cv::imread(file, cv::IMREAD_GRAYSCALE);
    if (grey.empty()) throw std::runtime_error("cannot read " + file);
    o.mask = DarkBackgroundMask(grey);
    cv::cvtColor(grey, o.bgr, cv::COLOR_GRAY2BGR);
    return o;
  }
  return WarpObject(MakeSyntheticObject(40 + i), 2.0 * a, 1.0, {0, 0}, 2, static_cast<uint64_t>(a));
}

SyntheticObject HandView(int k) { return WarpObject(MakeSyntheticHand(5), -12 + 8 * k, 1.0, {0, 0}, 2, 50 + k); }

std::string Label(int i) { return "obj" + std::to_string(i + 1); }

// Objects learned alone from views 0, 9, ..., 63 and the hand from three poses.
AppearanceModel LearnObjectsAndHand() {
  AppearanceModel m;
  for (int i = 0; i < kObjects; ++i)
    for (int a = 0; a < 72; a += 9) m.Learn({ObjectView(i, a).bgr, ObjectView(i, a).mask, {}}, Label(i));
  for (int k = 0; k < 3; ++k) m.Learn({HandView(k).bgr, HandView(k).mask, {}}, "hand");
  return m;
}

class DoubleCheckTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!testing::CoilDir()) std::printf("COIL-20 not found under %s: using synthetic objects\n", testing::SharedDataDir().c_str());
    model_ = new AppearanceModel(LearnObjectsAndHand());
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  static AppearanceModel* model_;
};
AppearanceModel* DoubleCheckTest::model_ = nullptr;

TEST_F(DoubleCheckTest, HandMaskSplitsTheRegionIntoObjectAndHand) {
  int object_right = 0, hand_right = 0, cases = 0;
  for (int i = 0; i < kObjects; ++i) {
    for (int a : {4, 31}) {
      const Composite c = Compose(ObjectView(i, a), HandView(a % 4), 24);
      const ConnectedRecognition r = model_->RecognizeConnected({c.bgr, c.region_mask, c.hand_mask, {}});
      ASSERT_EQ(r.parts.size(), 2u);
      EXPECT_FALSE(r.parts[0].hand);
      EXPECT_TRUE(r.parts[1].hand);
      object_right += r.parts[0].recognition.BestLabel() == Label(i);
      hand_right += r.parts[1].recognition.BestLabel() == "hand";
      ++cases;
    }
  }
  std::printf("with hand mask: object part right %d/%d, hand part right %d/%d\n", object_right, cases, hand_right, cases);
  EXPECT_GE(object_right, cases - 1) << object_right << "/" << cases;
  EXPECT_EQ(hand_right, cases);
}

TEST_F(DoubleCheckTest, WithoutHandMaskTheRegionIsExplainedAway) {
  int both = 0, cases = 0;
  for (int i = 0; i < kObjects; ++i) {
    for (int a : {2, 40}) {
      const Composite c = Compose(ObjectView(i, a), HandView(a % 4), 24);
      const ConnectedRecognition r = model_->RecognizeConnected({c.bgr, c.region_mask, cv::Mat(), {}});
      ASSERT_GE(r.parts.size(), 1u);
      bool object = false, hand = false;
      for (const RegionPart& p : r.parts) {
        object = object || p.recognition.BestLabel() == Label(i);
        hand = hand || p.recognition.BestLabel() == "hand";
      }
      both += object && hand;
      ++cases;
    }
  }
  std::printf("without hand mask: object and hand both found %d/%d\n", both, cases);
  EXPECT_GE(both, cases - 2) << both << "/" << cases;
}

// Learning an object from views where a hand holds it: the hand's features must stay out of
// the object's model, whether the hand is given by a mask or known by its views.
TEST_F(DoubleCheckTest, HandConnectedLearningKeepsTheHandOutOfTheObject) {
  AppearanceModel naive, masked, explained;
  for (int k = 0; k < 3; ++k)
    for (AppearanceModel* m : {&naive, &masked, &explained}) m->Learn({HandView(k).bgr, HandView(k).mask, {}}, "hand");
  const int obj = 2;
  for (int a = 0; a < 72; a += 18) {
    const Composite c = Compose(ObjectView(obj, a), HandView(a % 3), 24);
    naive.Learn({c.bgr, c.region_mask, {}}, Label(obj));
    const ConnectedLearnOutcome mo = masked.LearnConnected({c.bgr, c.region_mask, c.hand_mask, {}}, Label(obj), "hand");
    EXPECT_TRUE(mo.object.learned);
    EXPECT_GT(mo.hand_features, 10);
    const ConnectedLearnOutcome eo = explained.LearnConnected({c.bgr, c.region_mask, cv::Mat(), {}}, Label(obj), "hand");
    EXPECT_GT(eo.hand_features, 10);
  }
  // a new pose of the hand alone: the naive object model resembles it, the others do not
  const SyntheticObject hand = HandView(5);
  auto object_likelihood = [&](const AppearanceModel& m) {
    for (const ViewMatch& v : m.Recognize({hand.bgr, hand.mask, {}}).views)
      if (v.label == Label(obj)) return v.likelihood;
    return 0.0;
  };
  const double naive_p = object_likelihood(naive), masked_p = object_likelihood(masked),
               explained_p = object_likelihood(explained);
  std::printf("object-view likelihood of a hand image: naive %.4f, hand mask %.4f, hand views %.4f\n", naive_p,
              masked_p, explained_p);
  EXPECT_GT(naive_p, 0.01);
  EXPECT_LT(masked_p, 0.5 * naive_p) << "masked " << masked_p << " naive " << naive_p;
  EXPECT_LT(explained_p, 0.5 * naive_p) << "explained " << explained_p << " naive " << naive_p;
  // and the object alone is still recognised from the hand-connected learning
  const SyntheticObject alone = ObjectView(obj, 9);
  EXPECT_EQ(masked.Recognize({alone.bgr, alone.mask, {}}).BestLabel(), Label(obj));
  EXPECT_EQ(explained.Recognize({alone.bgr, alone.mask, {}}).BestLabel(), Label(obj));
}

TEST_F(DoubleCheckTest, HandConnectedLearningCanUpdateTheHand) {
  AppearanceModel m;
  m.Learn({HandView(0).bgr, HandView(0).mask, {}}, "hand");
  const Composite c = Compose(ObjectView(0, 0), HandView(4), 24);
  const ConnectedLearnOutcome o = m.LearnConnected({c.bgr, c.region_mask, c.hand_mask, {}}, Label(0), "hand", true);
  EXPECT_TRUE(o.object.learned);
  EXPECT_TRUE(o.hand_learned);
  EXPECT_EQ(o.hand.label, "hand");
  EXPECT_EQ(m.Labels(), (std::vector<std::string>{"hand", Label(0)}));
}

}  // namespace
}  // namespace macsi::appearance
