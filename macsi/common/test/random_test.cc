#include "macsi/common/random.h"

#include <gtest/gtest.h>

namespace macsi {
namespace {

TEST(RandomTest, SameSeedSameStream) {
  Rng a(42), b(42);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RandomTest, NamedStreamsDifferAndRepeat) {
  Rng a = Rng::Stream(7, "caregiver"), b = Rng::Stream(7, "noise"), c = Rng::Stream(7, "caregiver");
  EXPECT_NE(a.NextU64(), b.NextU64());
  Rng a2 = Rng::Stream(7, "caregiver");
  EXPECT_EQ(a2.NextU64(), c.NextU64());
}

TEST(RandomTest, UniformAndNormalMoments) {
  Rng r(1);
  double s = 0, s2 = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    double x = r.Normal();
    s += x;
    s2 += x * x;
  }
  EXPECT_NEAR(s / n, 0.0, 0.01);
  EXPECT_NEAR(s2 / n, 1.0, 0.02);
  for (int i = 0; i < 1000; ++i) {
    double u = r.Uniform(2, 3);
    EXPECT_GE(u, 2);
    EXPECT_LT(u, 3);
    int k = r.UniformInt(5);
    EXPECT_GE(k, 0);
    EXPECT_LT(k, 5);
  }
}

}  // namespace
}  // namespace macsi
