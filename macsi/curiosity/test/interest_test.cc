#include "macsi/curiosity/interest.h"

#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "macsi/common/error.h"

namespace macsi::curiosity {
namespace {

using V = std::vector<double>;

TEST(InterestTest, WindowProgressIsTheAppendixFormula) {
  // gamma_j = j, N = 5, delta = 4: |(g1 + g2 + g3) - (g3 + g4 + g5)| / 4 = |6 - 12| / 4
  EXPECT_DOUBLE_EQ(WindowProgress(V{1, 2, 3, 4, 5}, 4), 1.5);
  // only the last delta + 1 competences count
  EXPECT_DOUBLE_EQ(WindowProgress(V{100, -7, 1, 2, 3, 4, 5}, 4), 1.5);
  // delta = 2: |(g_{N-2} + g_{N-1}) - (g_{N-1} + g_N)| / 2 = |3 - 4| / 2
  EXPECT_DOUBLE_EQ(WindowProgress(V{3, 7, 4}, 2), 0.5);
  // delta = 6, N = 7: |(1 + 1 + 2 + 4) - (4 + 4 + 8 + 9)| / 6 = 17 / 6
  EXPECT_DOUBLE_EQ(WindowProgress(V{1, 1, 2, 4, 4, 8, 9}, 6), 17.0 / 6.0);
}

TEST(InterestTest, SharedMiddleTermCancels) {
  // gamma_{N - delta/2} is in both sums
  EXPECT_DOUBLE_EQ(WindowProgress(V{1, 2, 3, 4, 5}, 4), WindowProgress(V{1, 2, 50, 4, 5}, 4));
}

TEST(InterestTest, ProgressIsAbsolute) {
  EXPECT_DOUBLE_EQ(WindowProgress(V{5, 4, 3, 2, 1}, 4), 1.5);
  EXPECT_DOUBLE_EQ(WindowProgress(V{2, 2, 2, 2, 2}, 4), 0.0);
}

TEST(InterestTest, CostDivides) {
  EXPECT_DOUBLE_EQ(Interest(V{1, 2, 3, 4, 5}, 4, 1.0), 1.5);
  EXPECT_DOUBLE_EQ(Interest(V{1, 2, 3, 4, 5}, 4, 2.0), 0.75);
  EXPECT_DOUBLE_EQ(Interest(V{1, 2, 3, 4, 5}, 4, 0.5), 3.0);
}

TEST(InterestTest, SmallSampleRulePadsWithTheFirstCompetence) {
  // delta = 4 needs N >= 5; gamma = 1, 3, 5, 7, 9 arriving one by one
  EXPECT_DOUBLE_EQ(Interest(V{}, 4, 1.0), 0.0);
  EXPECT_DOUBLE_EQ(Interest(V{1}, 4, 1.0), 0.0);
  // [1 1 1 1 3]: |(1 + 1 + 1) - (1 + 1 + 3)| / 4
  EXPECT_DOUBLE_EQ(Interest(V{1, 3}, 4, 1.0), 0.5);
  // [1 1 1 3 5]: |3 - 9| / 4
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5}, 4, 1.0), 1.5);
  // [1 1 3 5 7]: |5 - 15| / 4
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5, 7}, 4, 1.0), 2.5);
  // N = delta + 1: the exact formula, |9 - 21| / 4
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5, 7, 9}, 4, 1.0), 3.0);
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5, 7, 9}, 4, 1.0), WindowProgress(V{1, 3, 5, 7, 9}, 4));
  // the cost applies to the small-sample estimate too
  EXPECT_DOUBLE_EQ(Interest(V{1, 3}, 4, 2.0), 0.25);
}

TEST(InterestTest, SmallSampleEstimateNeverExceedsTheFullWindowOfAConstantSlope) {
  // a steadily rising pair: the estimate grows with N up to the full-window value
  V h;
  double previous = 0.0;
  for (int n = 1; n <= 9; ++n) {
    h.push_back(0.5 * n);
    const double v = Interest(h, 6, 1.0);
    EXPECT_GE(v, previous) << "N = " << n;
    previous = v;
  }
  EXPECT_DOUBLE_EQ(previous, WindowProgress(h, 6));
}

TEST(InterestTest, WindowSmallSampleRuleUsesTheWindowTheSamplesFill) {
  const auto w = SmallSampleRule::kWindow;
  EXPECT_DOUBLE_EQ(Interest(V{}, 4, 1.0, w), 0.0);
  EXPECT_DOUBLE_EQ(Interest(V{1}, 4, 1.0, w), 0.0);
  // N = 2: [1 1 3], delta' = 2: |(1 + 1) - (1 + 3)| / 2
  EXPECT_DOUBLE_EQ(Interest(V{1, 3}, 4, 1.0, w), 1.0);
  // N = 3: delta' = 2, |g1 - g3| / 2
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5}, 4, 1.0, w), 2.0);
  // N = 4: delta' = 2 over the last three, |g2 - g4| / 2
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5, 7}, 4, 1.0, w), 2.0);
  EXPECT_DOUBLE_EQ(Interest(V{100, 3, 5, 7}, 4, 1.0, w), 2.0);
  // from N = delta + 1 both rules give the exact formula
  EXPECT_DOUBLE_EQ(Interest(V{1, 3, 5, 7, 9}, 4, 1.0, w), 3.0);
  EXPECT_DOUBLE_EQ(Interest(V{0, 1, 3, 5, 7, 9}, 4, 1.0, w), Interest(V{0, 1, 3, 5, 7, 9}, 4, 1.0));
  // delta = 6, N = 6: delta' = 4 over the last five
  EXPECT_DOUBLE_EQ(Interest(V{50, 1, 3, 5, 7, 9}, 6, 1.0, w), WindowProgress(V{1, 3, 5, 7, 9}, 4));
  // the cost divides, and the rule's name
  EXPECT_DOUBLE_EQ(Interest(V{1, 3}, 4, 2.0, w), 0.5);
  EXPECT_STREQ(SmallSampleRuleName(w), "window");
  EXPECT_STREQ(SmallSampleRuleName(SmallSampleRule::kPad), "pad");
}

TEST(InterestTest, RejectsBadInput) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WindowProgress(V{1, 2, 3, 4}, 4), Error);  // N < delta + 1
  EXPECT_THROW(WindowProgress(V{1, 2, 3, 4, 5}, 3), Error);
  EXPECT_THROW(WindowProgress(V{1, 2, 3}, 0), Error);
  EXPECT_THROW(Interest(V{1, 2}, 5, 1.0), Error);
  EXPECT_THROW(Interest(V{1, 2}, 4, 0.0), Error);
  EXPECT_THROW(Interest(V{1, 2}, 4, -1.0), Error);
  EXPECT_THROW(Interest(V{1, 2}, 4, nan), Error);
  EXPECT_THROW(Interest(V{1, nan}, 4, 1.0), Error);
}

}  // namespace
}  // namespace macsi::curiosity
