#include "core/rl/replay_table.h"

#include <gtest/gtest.h>

#include <vector>

namespace btrl::rl {
namespace {

TEST(RateLimiterTest, BlocksSamplesUntilMinInsertsReached) {
  RateLimiter l(RateLimiter::Sb3(/*learning_starts=*/3, /*gradient_steps=*/1));
  for (int i = 0; i < 3; ++i) {
    EXPECT_FALSE(l.CanSample());
    ASSERT_TRUE(l.CanInsert());
    l.Inserted();
  }
  EXPECT_FALSE(l.CanSample()) << "SB3 trains only once num_timesteps > learning_starts";
  l.Inserted();
  EXPECT_TRUE(l.CanSample());
}

TEST(RateLimiterTest, Sb3ScheduleAllowsExactlyGradientStepsPerInsert) {
  RateLimiter l(RateLimiter::Sb3(2, 3));
  int64_t samples_after[10] = {};
  for (int t = 0; t < 10; ++t) {
    ASSERT_TRUE(l.CanInsert()) << "insert " << t;
    l.Inserted();
    while (l.CanSample()) l.Sampled();
    samples_after[t] = l.samples();
  }
  // Inserts 1 and 2 are warm-up; from the third on, three samples each.
  EXPECT_EQ(samples_after[0], 0);
  EXPECT_EQ(samples_after[1], 0);
  EXPECT_EQ(samples_after[2], 3);
  EXPECT_EQ(samples_after[9], 24);
}

TEST(RateLimiterTest, BlocksInsertsUntilTheDueSamplesAreTaken) {
  RateLimiter l(RateLimiter::Sb3(0, 1));
  l.Inserted();
  EXPECT_FALSE(l.CanInsert());
  l.Sampled();
  EXPECT_TRUE(l.CanInsert());
  EXPECT_FALSE(l.CanSample());
}

TEST(RateLimiterTest, MaxLagLetsThatManyInsertsOweTheirSamples) {
  RateLimiter l(RateLimiter::Sb3(/*learning_starts=*/1, /*gradient_steps=*/2, /*max_lag=*/2));
  l.Inserted();  // warm-up
  EXPECT_EQ(l.SamplesAllowed(), 0);
  for (int owed = 1; owed <= 3; ++owed) {
    ASSERT_TRUE(l.CanInsert()) << "insert with " << owed - 1 << " inserts owing";
    l.Inserted();
    EXPECT_EQ(l.SamplesAllowed(), 2 * owed);
  }
  EXPECT_FALSE(l.CanInsert()) << "a fourth insert would exceed the lag of 2 owing inserts";
  l.Sampled();
  l.Sampled();
  EXPECT_TRUE(l.CanInsert());
  EXPECT_EQ(l.SamplesAllowed(), 4);
}

TEST(RateLimiterTest, ZeroGradientStepsNeverSamples) {
  RateLimiter l(RateLimiter::Sb3(0, 0));
  for (int i = 0; i < 5; ++i) {
    ASSERT_TRUE(l.CanInsert());
    l.Inserted();
    EXPECT_FALSE(l.CanSample());
  }
}

TEST(ReplayTableTest, DuplicateKeysAreRejectedAndCounted) {
  ReplayTable t(2, 1, 100, RateLimiter::Sb3(10, 1));
  std::vector<float> o{0.1f, 0.2f}, a{0.5f};
  ASSERT_TRUE(t.Insert({0, 0}, o, a, 1.0f, o, false).ok());
  ASSERT_TRUE(t.Insert({0, 1}, o, a, 1.0f, o, true).ok());
  Status dup = t.Insert({0, 1}, o, a, 1.0f, o, true);
  EXPECT_EQ(dup.code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(t.Insert({0, 0}, o, a, 1.0f, o, true).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(t.duplicates(), 2);
  EXPECT_EQ(t.buffer().total_added(), 2);
  ASSERT_TRUE(t.Insert({1, 0}, o, a, 1.0f, o, true).ok());
  EXPECT_EQ(t.buffer().total_added(), 3);
}

TEST(ReplayTableTest, NonFiniteTransitionChangesNothing) {
  ReplayTable t(2, 1, 100, RateLimiter::Sb3(0, 1));
  std::vector<float> o{0.1f, 0.2f}, a{0.5f};
  Status s = t.Insert({0, 0}, o, a, std::nanf(""), o, false);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(t.buffer().total_added(), 0);
  EXPECT_EQ(t.limiter().inserts(), 0);
  EXPECT_TRUE(t.Insert({0, 0}, o, a, 1.0f, o, false).ok()) << "the failed key was not consumed";
}

TEST(ReplayTableTest, InsertWaitsForTheRateLimiter) {
  ReplayTable t(2, 1, 100, RateLimiter::Sb3(0, 1));
  std::vector<float> o{0.1f, 0.2f}, a{0.5f};
  ASSERT_TRUE(t.Insert({0, 0}, o, a, 1.0f, o, false).ok());
  EXPECT_EQ(t.Insert({0, 1}, o, a, 1.0f, o, false).code(), StatusCode::kFailedPrecondition);
  Rng r(1);
  SacBatch b;
  ASSERT_TRUE(t.CanSample());
  t.Sample(4, r, &b);
  EXPECT_EQ(b.batch_size(), 4);
  EXPECT_TRUE(t.Insert({0, 1}, o, a, 1.0f, o, false).ok());
}

}  // namespace
}  // namespace btrl::rl
