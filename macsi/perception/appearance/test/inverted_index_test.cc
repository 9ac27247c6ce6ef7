#include "macsi/perception/appearance/inverted_index.h"

#include <cmath>

#include <gtest/gtest.h>

namespace macsi::appearance {
namespace {

IndexQuery Q(SparseCounts c) { return IndexQuery{std::move(c), {}}; }

TEST(InvertedIndexTest, IdenticalViewScoresOne) {
  InvertedIndex idx;
  idx.AddView(0, {{1, 2}, {2, 1}, {5, 1}});
  idx.AddView(1, {{2, 1}, {3, 4}});
  idx.AddView(2, {{7, 1}});
  idx.Refresh();
  const auto r = idx.Query(Q({{1, 2}, {2, 1}, {5, 1}}), 10);
  ASSERT_EQ(r.size(), 2u);  // view 2 shares nothing
  EXPECT_EQ(r[0].view, 0u);
  EXPECT_NEAR(r[0].score, 1.0, 1e-5);
  EXPECT_EQ(r[1].view, 1u);
  EXPECT_GT(r[1].score, 0.f);
  EXPECT_LT(r[1].score, 0.5f);
}

TEST(InvertedIndexTest, ScoreIsTheTfIdfCosine) {
  InvertedIndex idx({1.f}, /*sqrt_counts=*/false);
  idx.AddView(0, {{0, 1}, {1, 3}});
  idx.AddView(1, {{0, 2}});
  idx.Refresh();
  // idf = log((N + 1) / (df + 0.5)) with N = 2
  const double idf0 = std::log(3.0 / 2.5), idf1 = std::log(3.0 / 1.5);
  const auto r = idx.Query(Q({{0, 1}, {1, 1}}), 10);
  ASSERT_EQ(r.size(), 2u);
  const double q0 = idf0, q1 = idf1, v0 = idf0, v1 = 3 * idf1;
  const double expect0 = (q0 * v0 + q1 * v1) / (std::hypot(q0, q1) * std::hypot(v0, v1));
  EXPECT_EQ(r[0].view, 0u);
  EXPECT_NEAR(r[0].score, expect0, 1e-5);
  EXPECT_NEAR(r[1].score, q0 / std::hypot(q0, q1), 1e-5);  // view 1 is parallel to word 0
}

TEST(InvertedIndexTest, UnknownMassLowersScores) {
  InvertedIndex idx;
  idx.AddView(0, {{1, 1}, {2, 1}});
  idx.AddView(1, {{3, 1}});
  idx.Refresh();
  const float plain = idx.Query(Q({{1, 1}, {2, 1}}), 1)[0].score;
  IndexQuery q = Q({{1, 1}, {2, 1}});
  q.unknown = {10.f};
  const float diluted = idx.Query(q, 1)[0].score;
  EXPECT_LT(diluted, 0.5f * plain);
}

TEST(InvertedIndexTest, AccumulateRemoveAndFilter) {
  InvertedIndex idx;
  idx.AddView(0, {{1, 1}});
  idx.AddView(1, {{1, 1}, {2, 1}});
  idx.AddView(2, {{9, 1}});
  idx.Accumulate(0, {{2, 1}});
  idx.Refresh();
  EXPECT_TRUE(idx.ViewHasWord(0, 2));
  EXPECT_EQ(idx.num_postings(), 5u);
  auto r = idx.Query(Q({{1, 1}, {2, 1}}), 10, [](uint32_t v) { return v != 1; });
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].view, 0u);
  idx.RemoveViews({0});
  idx.Refresh();
  EXPECT_FALSE(idx.HasView(0));
  EXPECT_EQ(idx.num_views(), 2);
  EXPECT_EQ(idx.num_postings(), 3u);
  r = idx.Query(Q({{1, 1}, {2, 1}}), 10);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].view, 1u);
  EXPECT_NEAR(r[0].score, 1.0, 1e-5);
  const auto all = idx.AllViewCounts();
  EXPECT_TRUE(all[0].empty());
  EXPECT_EQ(all[1].size(), 2u);
}

TEST(InvertedIndexTest, ChannelsAverageTheirCosines) {
  InvertedIndex idx({3.f, 1.f});
  idx.SetWordChannel(10, 1);
  idx.SetWordChannel(11, 1);
  idx.AddView(0, {{1, 1}, {10, 1}});
  idx.AddView(1, {{2, 1}, {11, 1}});
  idx.Refresh();
  // the query matches view 0 in channel 0 (weight 3/4) and view 1 in channel 1 (weight 1/4)
  const auto r = idx.Query(Q({{1, 1}, {11, 1}}), 10);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].view, 0u);
  EXPECT_NEAR(r[0].score + r[1].score, 1.0, 1e-5);
  EXPECT_NEAR(r[0].score, 0.75 * idx.Query(Q({{1, 1}, {10, 1}}), 1)[0].score, 1e-5);
  // a query without channel-1 evidence is scored on channel 0 alone
  const auto r0 = idx.Query(Q({{1, 1}}), 10);
  ASSERT_EQ(r0.size(), 1u);
  EXPECT_NEAR(r0[0].score, 1.0, 1e-5);
}

}  // namespace
}  // namespace macsi::appearance
