// The Rng state accessors that the curiosity state relies on (macsi/common/random.h).
#include "macsi/common/random.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "macsi/common/error.h"

namespace macsi {
namespace {

TEST(RngStateTest, SetStateResumesTheStream) {
  Rng a(42);
  for (int i = 0; i < 1000; ++i) a.NextU64();
  const std::string state = a.State();
  std::vector<uint64_t> expected;
  for (int i = 0; i < 100; ++i) expected.push_back(a.NextU64());
  Rng b(7);
  b.SetState(state);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(b.NextU64(), expected[static_cast<size_t>(i)]);
  EXPECT_TRUE(a == b);
}

TEST(RngStateTest, StateDoesNotChangeTheStream) {
  Rng a(3), b(3);
  (void)a.State();
  EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngStateTest, RejectsGarbage) {
  Rng a(1), copy(1);
  EXPECT_THROW(a.SetState("1 2 3"), Error);
  EXPECT_THROW(a.SetState(""), Error);
  EXPECT_THROW(a.SetState(copy.State() + " 17"), Error);
  EXPECT_TRUE(a == copy);
}

}  // namespace
}  // namespace macsi
