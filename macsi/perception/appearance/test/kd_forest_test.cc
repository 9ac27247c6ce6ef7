#include "macsi/perception/appearance/kd_forest.h"

#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace macsi::appearance {
namespace {

std::vector<float> RandomRows(int n, int dim, Rng& rng) {
  std::vector<float> v(static_cast<size_t>(n) * dim);
  for (float& x : v) x = static_cast<float>(rng.Uniform());
  return v;
}

int ExactNearest(const std::vector<float>& data, int dim, const float* q) {
  int best = -1;
  float bd = std::numeric_limits<float>::infinity();
  for (size_t r = 0; r < data.size() / dim; ++r) {
    float d = 0;
    for (int k = 0; k < dim; ++k) d += (data[r * dim + k] - q[k]) * (data[r * dim + k] - q[k]);
    if (d < bd) bd = d, best = static_cast<int>(r);
  }
  return best;
}

TEST(KnnListTest, KeepsKBestWithoutDuplicates) {
  KnnList l(2);
  EXPECT_TRUE(l.Offer(3.f, 7));
  EXPECT_TRUE(l.Offer(1.f, 4));
  EXPECT_FALSE(l.Offer(1.f, 4));  // same row again
  EXPECT_TRUE(l.Offer(2.f, 9));
  EXPECT_FALSE(l.Offer(5.f, 1));
  ASSERT_EQ(l.size(), 2);
  EXPECT_EQ(l.row(0), 4u);
  EXPECT_EQ(l.row(1), 9u);
  EXPECT_FLOAT_EQ(l.Bound(), 2.f);
}

TEST(KdForestTest, FindsExactNeighbourOfStoredRows) {
  Rng rng(3);
  const int dim = 16, n = 2000;
  const std::vector<float> data = RandomRows(n, dim, rng);
  KdForest f;
  f.Build(data.data(), dim, 0, n, 4, 8, rng);
  for (int r = 0; r < n; r += 97) {
    KnnList knn(1);
    f.Search(data.data(), dim, data.data() + static_cast<size_t>(r) * dim, 32, &knn);
    ASSERT_EQ(knn.size(), 1);
    EXPECT_EQ(knn.row(0), static_cast<uint32_t>(r));
    EXPECT_FLOAT_EQ(knn.dist2(0), 0.f);
  }
}

TEST(KdForestTest, ApproximateSearchHasHighRecallOnClusters) {
  // clustered data, as visual descriptors are: queries are perturbed cluster members
  Rng rng(5);
  const int dim = 32, clusters = 300, per = 5;
  std::vector<float> centres = RandomRows(clusters, dim, rng);
  std::vector<float> data;
  for (int c = 0; c < clusters; ++c)
    for (int i = 0; i < per; ++i)
      for (int k = 0; k < dim; ++k) data.push_back(centres[c * dim + k] + static_cast<float>(rng.Normal(0, 0.03)));
  const int n = clusters * per;
  KdForest f;
  f.Build(data.data(), dim, 0, n, 4, 8, rng);
  int hits = 0, queries = 0;
  for (int c = 0; c < clusters; c += 3, ++queries) {
    std::vector<float> q(dim);
    for (int k = 0; k < dim; ++k) q[k] = centres[c * dim + k] + static_cast<float>(rng.Normal(0, 0.03));
    KnnList knn(1);
    f.Search(data.data(), dim, q.data(), 48, &knn);
    hits += knn.size() == 1 && static_cast<int>(knn.row(0)) == ExactNearest(data, dim, q.data());
  }
  EXPECT_GE(static_cast<double>(hits) / queries, 0.9) << hits << "/" << queries;
}

TEST(KdForestTest, SubRangeOnlyReturnsItsRows) {
  Rng rng(7);
  const int dim = 8;
  const std::vector<float> data = RandomRows(500, dim, rng);
  KdForest f;
  f.Build(data.data(), dim, 100, 300, 2, 4, rng);
  for (int r = 0; r < 500; r += 13) {
    KnnList knn(3);
    f.Search(data.data(), dim, data.data() + static_cast<size_t>(r) * dim, 64, &knn);
    for (int i = 0; i < knn.size(); ++i) {
      EXPECT_GE(knn.row(i), 100u);
      EXPECT_LT(knn.row(i), 300u);
    }
  }
}

}  // namespace
}  // namespace macsi::appearance
