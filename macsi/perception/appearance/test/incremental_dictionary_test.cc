#include "macsi/perception/appearance/incremental_dictionary.h"

#include <bit>
#include <vector>

#include <gtest/gtest.h>

#include "macsi/common/random.h"

namespace macsi::appearance {
namespace {

std::vector<float> Unit(int dim, Rng& rng) {
  std::vector<float> v(dim);
  double n = 0;
  for (float& x : v) x = static_cast<float>(rng.Normal()), n += x * x;
  for (float& x : v) x = static_cast<float>(x / std::sqrt(n));
  return v;
}

TEST(IncrementalDictionaryTest, NewWordOnlyBeyondRadius) {
  DictionaryConfig cfg;
  IncrementalDictionary d(3, 1.0, cfg, 1);
  const float a[3] = {0, 0, 0}, near[3] = {0.5f, 0, 0}, far[3] = {2, 0, 0};
  bool created = false;
  EXPECT_EQ(d.Learn(a, &created), 0u);
  EXPECT_TRUE(created);
  EXPECT_EQ(d.Learn(near, &created), 0u);  // within the radius: the existing word
  EXPECT_FALSE(created);
  EXPECT_EQ(d.Learn(far, &created), 1u);
  EXPECT_TRUE(created);
  EXPECT_EQ(d.size(), 2u);
  EXPECT_EQ(d.learned_descriptors(), 3u);
  // the word keeps the descriptor that created it
  EXPECT_FLOAT_EQ(d.Word(0)[0], 0.f);
  const std::vector<WordMatch> m = d.Nearest(near, 2);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].word, 0u);
  EXPECT_NEAR(m[0].distance, 0.5, 1e-6);
  EXPECT_NEAR(m[1].distance, 1.5, 1e-6);
}

TEST(IncrementalDictionaryTest, ForestsFollowTheBinaryCounter) {
  DictionaryConfig cfg;
  cfg.linear_block = 16;
  IncrementalDictionary d(8, 1e-6, cfg, 2);
  Rng rng(4);
  for (int i = 1; i <= 16 * 37 + 5; ++i) {
    d.Add(Unit(8, rng).data());
    const uint32_t blocks = d.size() / 16;
    ASSERT_EQ(d.num_forests(), std::popcount(blocks)) << "after " << i << " words";
    ASSERT_EQ(d.num_linear(), d.size() % 16);
  }
}

TEST(IncrementalDictionaryTest, ApproximateNearestAgreesWithExact) {
  DictionaryConfig cfg;
  IncrementalDictionary d(128, 0.4, cfg, 3);
  Rng rng(9);
  // clusters of descriptors, learned in a random order
  std::vector<std::vector<float>> centres;
  for (int c = 0; c < 400; ++c) centres.push_back(Unit(128, rng));
  auto sample = [&](int c) {
    std::vector<float> v = centres[c];
    for (float& x : v) x += static_cast<float>(rng.Normal(0, 0.02));
    return v;
  };
  for (int i = 0; i < 4000; ++i) d.Learn(sample(rng.UniformInt(400)).data());
  // tight clusters: close to one word per cluster, not one per descriptor
  EXPECT_LT(d.size(), 800u);
  EXPECT_GE(d.size(), 400u);
  int agree = 0;
  for (int q = 0; q < 300; ++q) {
    const std::vector<float> v = sample(q);
    const std::vector<WordMatch> m = d.Nearest(v.data(), 1);
    ASSERT_EQ(m.size(), 1u);
    agree += m[0].word == d.NearestExact(v.data()).word;
  }
  EXPECT_GE(agree, 285) << "approximate search recall " << agree << "/300";
}

TEST(IncrementalDictionaryTest, ReloadAnswersIdentically) {
  DictionaryConfig cfg;
  cfg.linear_block = 32;
  IncrementalDictionary d(16, 0.3, cfg, 11);
  Rng rng(12);
  for (int i = 0; i < 1000; ++i) d.Learn(Unit(16, rng).data());
  BinaryWriter w;
  d.Serialize(w);
  BinaryReader r(w.bytes(), "dict");
  const IncrementalDictionary back = IncrementalDictionary::Deserialize(r, 0.3, cfg, 11);
  EXPECT_EQ(back.size(), d.size());
  EXPECT_EQ(back.learned_descriptors(), d.learned_descriptors());
  EXPECT_EQ(back.num_forests(), d.num_forests());
  for (int q = 0; q < 200; ++q) {
    const std::vector<float> v = Unit(16, rng);
    const auto a = d.Nearest(v.data(), 3), b = back.Nearest(v.data(), 3);
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) {
      EXPECT_EQ(a[i].word, b[i].word);
      EXPECT_EQ(a[i].distance, b[i].distance);
    }
  }
}

TEST(IncrementalDictionaryTest, TruncatedBytesThrow) {
  DictionaryConfig cfg;
  IncrementalDictionary d(4, 0.3, cfg, 1);
  const float a[4] = {1, 2, 3, 4};
  d.Add(a);
  BinaryWriter w;
  d.Serialize(w);
  const std::string cut = w.bytes().substr(0, w.bytes().size() - 3);
  BinaryReader r(cut, "dict");
  EXPECT_THROW(IncrementalDictionary::Deserialize(r, 0.3, cfg, 1), Error);
}

}  // namespace
}  // namespace macsi::appearance
