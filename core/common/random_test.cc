#include "core/common/random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace btrl {
namespace {

TEST(RngTest, SameSeedGivesSameSequence) {
  Rng a(7), b(7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(RngTest, SequenceIsPinnedAcrossBuilds) {
  // Pinned so a change to the generator or its seeding (which would silently change every recorded
  // run) fails loudly.
  // The values were computed outside btrl (a 20-line Python transcription of the published
  // SplitMix64 and xoshiro256** reference code): SplitMix64(0) starts e220a8397b1dcdaf, the
  // constant every SplitMix64 implementation prints first.
  Rng r(0);
  const Rng::State s = r.Save();
  EXPECT_EQ(s[0], 0xe220a8397b1dcdafULL);
  EXPECT_EQ(s[1], 0x6e789e6aa1b965f4ULL);
  EXPECT_EQ(s[2], 0x06c45d188009454fULL);
  EXPECT_EQ(s[3], 0xf88bb8a8724c81ecULL);
  EXPECT_EQ(r.NextU64(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(r.NextU64(), 0xbf6e1f784956452aULL);
  Rng r42(42);
  EXPECT_EQ(r42.NextU64(), 0x15780b2e0c2ec716ULL);
}

TEST(RngTest, DeriveDependsOnLabelsNotOnDrawsFromParent) {
  Rng parent(123);
  Rng c1 = parent.Derive({"sac", 3});
  parent.NextU64();
  parent.NextU64();
  Rng c2 = parent.Derive({"sac", 3});
  EXPECT_EQ(c1.NextU64(), c2.NextU64());
  Rng other = Rng(123).Derive({"sac", 4});
  Rng swapped = Rng(123).Derive({3, "sac"});
  Rng c3 = Rng(123).Derive({"sac", 3});
  const uint64_t v = c3.NextU64();
  EXPECT_NE(other.NextU64(), v);
  EXPECT_NE(swapped.NextU64(), v);
}

TEST(RngTest, SaveRestoreContinuesTheSameSequence) {
  Rng a(9);
  for (int i = 0; i < 10; ++i) a.NextU64();
  Rng b(0);
  b.Restore(a.seed(), a.Save());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.Normal(), b.Normal());
}

TEST(RngTest, UniformAndNormalHaveTheRightMoments) {
  Rng r(1);
  const int n = 200000;
  double su = 0, sn = 0, sn2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.Uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    const double z = r.Normal();
    sn += z;
    sn2 += z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.02);
}

TEST(RngTest, UniformIntCoversRangeWithoutBias) {
  Rng r(5);
  std::array<int, 7> counts{};
  for (int i = 0; i < 70000; ++i) counts[r.UniformInt(7)]++;
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

}  // namespace
}  // namespace btrl
