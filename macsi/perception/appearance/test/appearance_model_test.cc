#include "macsi/perception/appearance/appearance_model.h"

#include <filesystem>
#include <fstream>
#include <tuple>

#include <gtest/gtest.h>

#include "macsi/common/error.h"
#include "macsi/common/file_io.h"
#include "macsi/perception/appearance/test/test_images.h"

namespace macsi::appearance {
namespace {

namespace fs = std::filesystem;
using testing::MakeSyntheticObject;
using testing::SyntheticObject;
using testing::WarpObject;

AppearanceInput In(const SyntheticObject& o) { return {o.bgr, o.mask, {}}; }

// A model that learned n synthetic objects, two views each (upright and rotated by 30 degrees).
AppearanceModel Trained(int n, std::vector<SyntheticObject>* objects = nullptr) {
  AppearanceModel m;
  for (int i = 0; i < n; ++i) {
    const SyntheticObject o = MakeSyntheticObject(100 + i);
    m.Learn(In(o), "obj" + std::to_string(i));
    m.Learn(In(WarpObject(o, 30, 1.0, {0, 0}, 0, 1)), "obj" + std::to_string(i));
    if (objects) objects->push_back(o);
  }
  return m;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("macsi_appearance_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(AppearanceModelTest, ViewProbabilitiesSumToOneWhenEveryCandidateIsRanked) {
  std::vector<SyntheticObject> objects;
  const AppearanceModel m = Trained(2, &objects);  // 4 views at most, fewer than max_results
  for (int i = 0; i < 2; ++i) {
    const Recognition r = m.Recognize(In(WarpObject(objects[i], 8, 1.0, {2.f, 1.f}, 4, 11 + i)));
    ASSERT_FALSE(r.views.empty());
    ASSERT_LT(static_cast<int>(r.views.size()), m.config().recognition.max_results);
    double sum = 0.0;
    for (const ViewMatch& v : r.views) sum += v.probability;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    // the best view's share exceeds its cosine when the others match little
    EXPECT_GT(r.views[0].probability, r.views[0].likelihood);
  }
}

TEST(AppearanceModelTest, RecognisesNewViewsOfLearnedObjects) {
  std::vector<SyntheticObject> objects;
  const AppearanceModel m = Trained(6, &objects);
  EXPECT_EQ(m.Labels().size(), 6u);
  int right = 0, total = 0;
  for (int i = 0; i < 6; ++i) {
    for (int k = 0; k < 3; ++k, ++total) {
      const SyntheticObject v = WarpObject(objects[i], -12 + 12 * k, 0.9 + 0.1 * k, {3.f, -2.f}, 4, 7 * i + k);
      const Recognition r = m.Recognize(In(v));
      ASSERT_FALSE(r.views.empty());
      right += r.BestLabel() == "obj" + std::to_string(i);
      // likelihoods in [0, 1], ranked, and n = the label's known views
      for (size_t j = 0; j < r.views.size(); ++j) {
        EXPECT_GE(r.views[j].likelihood, 0.0);
        EXPECT_LE(r.views[j].likelihood, 1.0);
        if (j > 0) {
          EXPECT_LE(r.views[j].likelihood, r.views[j - 1].likelihood);
        }
        EXPECT_EQ(r.views[j].label_views, m.ViewsOfLabel(r.views[j].label));
      }
      // probabilities: the likelihoods over one normaliser, at most 1 in sum
      double probability_sum = 0.0;
      for (const ViewMatch& x : r.views) {
        probability_sum += x.probability;
        EXPECT_GT(x.probability, 0.0);
        EXPECT_NEAR(x.probability * r.views[0].likelihood, x.likelihood * r.views[0].probability, 1e-12);
      }
      EXPECT_LE(probability_sum, 1.0 + 1e-9);
      // entities: ranked, each at least as likely as its best view, at most 1
      for (size_t j = 0; j < r.entities.size(); ++j) {
        const EntityMatch& e = r.entities[j];
        if (j > 0) {
          EXPECT_LE(e.likelihood, r.entities[j - 1].likelihood);
        }
        EXPECT_LE(e.likelihood, 1.0);
        for (const ViewMatch& v : r.views)
          if (v.entity == e.entity) {
            EXPECT_GE(e.likelihood, v.likelihood);
          }
      }
    }
  }
  EXPECT_GE(right, total - 1) << right << "/" << total;
}

TEST(AppearanceModelTest, RecognizeLabelLooksAtOneLabelOnly) {
  std::vector<SyntheticObject> objects;
  const AppearanceModel m = Trained(3, &objects);
  const SyntheticObject v = WarpObject(objects[0], 10, 1.0, {1, 1}, 3, 4);
  const Recognition own = m.RecognizeLabel(In(v), "obj0"), other = m.RecognizeLabel(In(v), "obj2");
  ASSERT_FALSE(own.views.empty());
  for (const ViewMatch& x : own.views) EXPECT_EQ(x.label, "obj0");
  for (const ViewMatch& x : other.views) EXPECT_EQ(x.label, "obj2");
  EXPECT_GT(own.BestLikelihood(), 2 * other.BestLikelihood());
  EXPECT_TRUE(m.RecognizeLabel(In(v), "nobody").views.empty());
}

TEST(AppearanceModelTest, UnseenObjectIsUnknownOrWeak) {
  const AppearanceModel m = Trained(4);
  const Recognition r = m.Recognize(In(MakeSyntheticObject(999)));
  const Recognition known = m.Recognize(In(WarpObject(MakeSyntheticObject(100), 5, 1.0, {1, 1}, 3, 2)));
  EXPECT_FALSE(known.unknown);
  EXPECT_LT(r.BestLikelihood(), 0.5 * known.BestLikelihood());
  // an empty model knows nothing
  const Recognition none = AppearanceModel().Recognize(In(MakeSyntheticObject(1)));
  EXPECT_TRUE(none.unknown);
  EXPECT_TRUE(none.views.empty());
  EXPECT_EQ(none.BestLabel(), "");
}

TEST(AppearanceModelTest, RecognitionNeverChangesTheModel) {
  std::vector<SyntheticObject> objects;
  const AppearanceModel m = Trained(3, &objects);
  const std::string before = m.Serialize();
  const ModelStats s = m.Stats();
  for (int i = 0; i < 5; ++i) {
    m.Recognize(In(WarpObject(objects[i % 3], 40, 1.2, {5, 5}, 6, i)));
    m.Recognize(In(MakeSyntheticObject(500 + i)));  // unseen: its words would be new
    m.RecognizeConnected({objects[0].bgr, objects[0].mask, cv::Mat(), cv::Mat()});
  }
  EXPECT_EQ(m.Serialize(), before);
  EXPECT_EQ(m.Stats().keypoint_words, s.keypoint_words);
  EXPECT_EQ(m.Stats().views, s.views);
}

TEST(AppearanceModelTest, SameViewReinforcesOtherViewCreates) {
  AppearanceModel m;
  const SyntheticObject o = MakeSyntheticObject(7);
  const LearnOutcome a = m.Learn(In(o), "toy");
  EXPECT_TRUE(a.learned && a.new_view && a.new_entity);
  EXPECT_GT(a.new_keypoint_words, 0);
  const LearnOutcome b = m.Learn(In(WarpObject(o, 0, 1.0, {0, 0}, 2, 3)), "toy");
  EXPECT_FALSE(b.new_view) << "likelihood " << b.likelihood;
  EXPECT_EQ(b.view, a.view);
  EXPECT_GE(b.likelihood, m.config().recognition.new_view_likelihood);
  const LearnOutcome c = m.Learn(In(MakeSyntheticObject(8)), "toy");  // another side of the toy
  EXPECT_TRUE(c.new_view);
  EXPECT_FALSE(c.new_entity);
  EXPECT_EQ(m.ViewsOfLabel("toy"), 2);
  // learning quantises: the keypoint dictionary does not grow by one word per descriptor
  const ModelStats s = m.Stats();
  EXPECT_LT(s.keypoint_word_ratio(), 0.8);
  EXPECT_GT(s.memory_bytes, 0u);
}

TEST(AppearanceModelTest, ResampledLearningMatchesASmallMoveBetter) {
  // small objects in a frame (enlarged crops), seen again a fraction of a pixel away and turned
  // a little: a view learned with its other samplings (half a pixel off, turned) matches them
  // better, and is chosen as before
  AppearanceConfig shifted_cfg;
  shifted_cfg.crop.learn_phase_shifts = 3;
  shifted_cfg.crop.learn_turns_deg = 15;
  shifted_cfg.crop.learn_turn_steps = 2;
  double plain_sum = 0, shifted_sum = 0;
  for (uint64_t seed : {21, 22, 23}) {
    const SyntheticObject big = MakeSyntheticObject(seed, 256);
    SyntheticObject o;
    std::tie(o.bgr, o.mask) = testing::InFrame(big, cv::Rect(300, 200, 72, 72), cv::Scalar(0, 0, 0), false);
    AppearanceModel plain, shifted(shifted_cfg);
    const LearnOutcome a = plain.Learn(In(o), "toy");
    const LearnOutcome b = shifted.Learn(In(o), "toy");
    EXPECT_TRUE(a.new_view && b.new_view);
    EXPECT_EQ(shifted.ViewsOfLabel("toy"), 1);
    EXPECT_GT(shifted.Stats().mid_words, plain.Stats().mid_words);
    for (double turn : {0.0, 12.0}) {
      const SyntheticObject moved = WarpObject(o, turn, 1.0, {0.3f, 0.6f}, 1, seed);
      plain_sum += plain.Recognize(In(moved)).views.at(0).likelihood;
      shifted_sum += shifted.Recognize(In(moved)).views.at(0).likelihood;
    }
  }
  EXPECT_GT(shifted_sum, plain_sum) << "plain " << plain_sum << ", shifted " << shifted_sum;
}

TEST(AppearanceModelTest, FeaturelessInputLeavesTheModelUntouched) {
  AppearanceModel m = Trained(1);
  const std::string before = m.Serialize();
  const cv::Mat flat(64, 64, CV_8UC3, cv::Scalar(90, 90, 90));
  const LearnOutcome o = m.Learn({flat, cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)), {}}, "nothing");
  EXPECT_FALSE(o.learned);
  LowLevelFeatures one = ExtractLowLevelFeatures(In(MakeSyntheticObject(3)), m.config());
  one = SelectFeatures(one, std::vector<bool>(one.keypoints.size(), false), std::vector<bool>(one.superpixels.size(), false));
  EXPECT_FALSE(m.Learn(one, "nothing").learned);
  EXPECT_EQ(m.Serialize(), before);
  EXPECT_EQ(m.ViewsOfLabel("nothing"), 0);
}

TEST(AppearanceModelTest, UnlabelledLearningJoinsOrCreatesEntities) {
  AppearanceModel m;
  const SyntheticObject o = MakeSyntheticObject(21);
  const LearnOutcome a = m.Learn(In(o), "");
  EXPECT_TRUE(a.new_entity);
  EXPECT_EQ(a.label, "entity_0");
  const LearnOutcome b = m.Learn(In(WarpObject(o, 10, 1.0, {2, 0}, 3, 1)), "");
  EXPECT_FALSE(b.new_entity);
  EXPECT_EQ(b.entity, a.entity);
  const LearnOutcome c = m.Learn(In(MakeSyntheticObject(22)), "");
  EXPECT_TRUE(c.new_entity);
  EXPECT_EQ(c.label, "entity_1");
}

TEST(AppearanceModelTest, ForgetRemovesAnObjectCleanly) {
  std::vector<SyntheticObject> objects;
  AppearanceModel m = Trained(3, &objects);
  const int views = m.Stats().views;
  EXPECT_TRUE(m.Forget("obj1"));
  EXPECT_FALSE(m.Forget("obj1"));
  EXPECT_EQ(m.Stats().views, views - 2);
  EXPECT_EQ(m.ViewsOfLabel("obj1"), 0);
  EXPECT_EQ(m.Labels(), (std::vector<std::string>{"obj0", "obj2"}));
  const Recognition r = m.Recognize(In(objects[1]));
  for (const ViewMatch& v : r.views) EXPECT_NE(v.label, "obj1");
  EXPECT_EQ(m.Recognize(In(objects[2])).BestLabel(), "obj2");
  // it can be learned again, and survives a save/load
  m.Learn(In(objects[1]), "obj1");
  EXPECT_EQ(m.Recognize(In(WarpObject(objects[1], 5, 1, {0, 0}, 2, 9))).BestLabel(), "obj1");
  const AppearanceModel back = AppearanceModel::Deserialize(m.Serialize(), "mem");
  EXPECT_EQ(back.Serialize(), m.Serialize());
  EXPECT_EQ(back.Labels(), m.Labels());
}

TEST(AppearanceModelTest, SaveLoadRecognisesIdenticallyAndResumesLearning) {
  std::vector<SyntheticObject> objects;
  AppearanceModel m = Trained(4, &objects);
  const fs::path dir = TempDir("saveload");
  m.Save(dir / "model.bin");
  AppearanceModel back = AppearanceModel::Load(dir / "model.bin");
  EXPECT_EQ(back.Serialize(), m.Serialize());
  for (int i = 0; i < 4; ++i) {
    const SyntheticObject v = WarpObject(objects[i], 20, 1.05, {2, 3}, 5, i);
    const Recognition a = m.Recognize(In(v)), b = back.Recognize(In(v));
    ASSERT_EQ(a.views.size(), b.views.size());
    for (size_t j = 0; j < a.views.size(); ++j) {
      EXPECT_EQ(a.views[j].view, b.views[j].view);
      EXPECT_EQ(a.views[j].label, b.views[j].label);
      EXPECT_EQ(a.views[j].likelihood, b.views[j].likelihood);
    }
  }
  // learning after the restart gives the same model as learning without one
  const SyntheticObject extra = MakeSyntheticObject(77);
  m.Learn(In(extra), "new");
  back.Learn(In(extra), "new");
  EXPECT_EQ(back.Serialize(), m.Serialize());
  fs::remove_all(dir);
}

TEST(AppearanceModelTest, DamagedFilesGiveClearErrorsAndKeepTheGoodFile) {
  const AppearanceModel m = Trained(2);
  const fs::path dir = TempDir("damaged");
  const fs::path good = dir / "model.bin";
  m.Save(good);
  const std::string bytes = ReadFile(good);

  auto expect_error = [&](const std::string& content, const std::string& needle) {
    const fs::path bad = dir / "bad.bin";
    WriteFileAtomic(bad, content);
    try {
      AppearanceModel::Load(bad);
      ADD_FAILURE() << "no error for " << needle;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("bad.bin"), std::string::npos) << e.what();
    }
  };
  expect_error(bytes.substr(0, bytes.size() / 2), "truncated");
  expect_error(bytes.substr(0, 10), "truncated");
  std::string flipped = bytes;
  flipped[bytes.size() - 7] ^= 0x20;
  expect_error(flipped, "checksum");
  std::string magic = bytes;
  magic[0] = 'X';
  expect_error(magic, "magic");
  std::string version = bytes;
  version[8] = 99;
  expect_error(version, "version");
  expect_error(bytes + "x", "unexpected bytes");

  // a save interrupted before its rename leaves a temporary file; the model file is intact
  {
    std::ofstream stale(good.string() + ".tmp.12345", std::ios::binary);
    stale << bytes.substr(0, 100);
  }
  EXPECT_EQ(ReadFile(good), bytes);
  EXPECT_EQ(AppearanceModel::Load(good).Serialize(), m.Serialize());
  // a failing save (the target is a directory) throws and leaves the previous file alone
  fs::create_directories(dir / "blocked");
  EXPECT_THROW(m.Save(dir / "blocked"), Error);
  EXPECT_EQ(ReadFile(good), bytes);
  fs::remove_all(dir);
}

TEST(AppearanceModelTest, OrbModelsWorkAndRefuseSiftFeatures) {
  AppearanceConfig cfg;
  cfg.keypoints.type = KeypointType::kOrb;
  AppearanceModel m(cfg);
  std::vector<SyntheticObject> objects;
  for (int i = 0; i < 3; ++i) {
    objects.push_back(MakeSyntheticObject(300 + i));
    m.Learn(In(objects.back()), "o" + std::to_string(i));
  }
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(m.Recognize(In(WarpObject(objects[i], 8, 1.0, {1, 2}, 3, i))).BestLabel(), "o" + std::to_string(i));
  const LowLevelFeatures sift = ExtractLowLevelFeatures(In(objects[0]), AppearanceConfig{});
  EXPECT_THROW(m.Learn(sift, "o0"), Error);
}

}  // namespace
}  // namespace macsi::appearance
