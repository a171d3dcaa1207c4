#include "core/rl/replay_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <vector>

namespace btrl::rl {
namespace {

void AddTagged(ReplayBuffer& rb, float tag, bool terminal) {
  std::vector<float> obs(rb.obs_dim(), tag), next(rb.obs_dim(), tag + 0.5f), act(rb.action_dim(), -tag);
  ASSERT_TRUE(rb.Add(obs, act, tag * 10, next, terminal).ok());
}

TEST(ReplayBufferTest, ObstacleTransitionTakesAtMost100Bytes) {
  ReplayBuffer rb(6, 2, 1000000);
  EXPECT_EQ(rb.bytes_per_transition(), 61);
  EXPECT_EQ(rb.allocated_bytes(), 0);  // nothing allocated before the first Add
}

TEST(ReplayBufferTest, SampledRowsKeepTheirFieldsTogether) {
  ReplayBuffer rb(3, 2, 100);
  for (int i = 0; i < 10; ++i) AddTagged(rb, static_cast<float>(i), i % 3 == 0);
  SacBatch batch;
  Rng rng(1);
  rb.Sample(64, rng, &batch);
  std::set<int> seen;
  for (int b = 0; b < 64; ++b) {
    const float tag = batch.obs_pair[b][0].item<float>();
    seen.insert(static_cast<int>(tag));
    EXPECT_EQ(batch.obs_pair[64 + b][2].item<float>(), tag + 0.5f);
    EXPECT_EQ(batch.action[b][1].item<float>(), -tag);
    EXPECT_EQ(batch.reward[b].item<float>(), tag * 10);
    EXPECT_EQ(batch.terminal[b].item<float>(), static_cast<int>(tag) % 3 == 0 ? 1.0f : 0.0f);
  }
  EXPECT_GT(seen.size(), 7u);
}

TEST(ReplayBufferTest, OverwritesTheOldestWhenFull) {
  ReplayBuffer rb(1, 1, 4);
  for (int i = 0; i < 6; ++i) AddTagged(rb, static_cast<float>(i), false);
  EXPECT_EQ(rb.size(), 4);
  SacBatch batch;
  Rng rng(2);
  rb.Sample(200, rng, &batch);
  EXPECT_GE(batch.obs_pair.narrow(0, 0, 200).min().item<float>(), 2.0f);
}

TEST(ReplayBufferTest, RejectsNonFiniteRewardsAndKeepsItsContents) {
  ReplayBuffer rb(2, 1, 10);
  std::vector<float> o{0, 0}, a{0};
  EXPECT_FALSE(rb.Add(o, a, std::nanf(""), o, false).ok());
  std::vector<float> bad{0, INFINITY};
  EXPECT_FALSE(rb.Add(bad, a, 1.0f, o, false).ok());
  EXPECT_EQ(rb.size(), 0);
}

TEST(ReplayBufferTest, RowsWrittenBackSampleIdentically) {
  ReplayBuffer a(2, 1, 5), b(2, 1, 5);
  for (int i = 0; i < 8; ++i) AddTagged(a, static_cast<float>(i), i == 7);
  std::vector<float> row(a.floats_per_row());
  for (int64_t k = a.total_added() - a.size(); k < a.total_added(); ++k) {
    bool term;
    a.ReadRow(k, row.data(), &term);
    b.WriteRow(k, row.data(), term);
  }
  b.SetTotalAdded(a.total_added());
  SacBatch ba, bb;
  Rng r1(3), r2(3);
  a.Sample(32, r1, &ba);
  b.Sample(32, r2, &bb);
  EXPECT_TRUE(at::equal(ba.obs_pair, bb.obs_pair));
  EXPECT_TRUE(at::equal(ba.terminal, bb.terminal));
}

}  // namespace
}  // namespace btrl::rl
