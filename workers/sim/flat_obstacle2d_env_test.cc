#include "workers/sim/flat_obstacle2d_env.h"

#include <gtest/gtest.h>

namespace btrl::sim {
namespace {

namespace o2d = tasks::obstacle2d;

TEST(FlatObstacle2dEnvTest, FullRightActionsCollideWithTheObstacle) {
  FlatObstacle2dEnv env;
  ASSERT_TRUE(env.Reset({0.2, 0.1, 0.4}).ok());
  const float right[2] = {1.0f, 0.0f};
  FlatStep s;
  int n = 0;
  do {
    s = env.Step(right);
    ++n;
  } while (!s.done());
  EXPECT_TRUE(s.terminal);
  EXPECT_EQ(env.outcome(), tasks::Outcome::kCollision);
  EXPECT_EQ(n, 8);  // 5 way-points per step: x = 0.40 is the 40th
  EXPECT_EQ(env.world().steps(), 40);
}

// With the BT's AN bound (flat_action_bound 0.5) one full action is a 0.5 m move: 50 way-points.
TEST(FlatObstacle2dEnvTest, AWiderActionBoundMovesFurtherPerAction) {
  FlatObstacle2dEnv env(/*budget_observed=*/false, /*move_bound=*/0.5);
  ASSERT_TRUE(env.Reset({0.05, 0.05, 0.6}).ok());
  const float up_right[2] = {0.4f, 1.0f};  // dx 0.2, dz 0.5: 54 way-points of 0.01 or less
  FlatStep s = env.Step(up_right);
  ASSERT_FALSE(s.done());
  EXPECT_EQ(env.world().steps(), 54);
  float obs[5];
  env.Observe(obs);
  EXPECT_NEAR(obs[3], 0.2, 1e-6);
  EXPECT_NEAR(obs[4], 0.55, 1e-6);
}

TEST(FlatObstacle2dEnvTest, ReachingTheGoalToleranceSucceedsWithTheCompletionReward) {
  FlatObstacle2dEnv env;
  ASSERT_TRUE(env.Reset({0.05, 0.05, 0.2}).ok());
  // Climb over the low obstacle, go right, come down near G.
  const float up[2] = {0.0f, 1.0f}, right[2] = {1.0f, 0.0f}, down[2] = {0.0f, -1.0f};
  for (int i = 0; i < 2; ++i) ASSERT_FALSE(env.Step(up).done());
  for (int i = 0; i < 20; ++i) ASSERT_FALSE(env.Step(right).done());
  FlatStep s = env.Step(down);
  ASSERT_FALSE(s.done());  // z = 0.10: 0.05 away from G
  const float down_part[2] = {0.0f, -0.9f};  // 0.045 in 5 way-points of 0.009
  s = env.Step(down_part);  // z = 0.091, 0.082, 0.073, 0.064: inside 0.02 at the fourth
  EXPECT_TRUE(s.terminal);
  EXPECT_EQ(env.outcome(), tasks::Outcome::kSuccess);
  const int steps = env.world().steps();
  EXPECT_EQ(steps, 10 + 100 + 5 + 4);
  EXPECT_GT(s.reward, 30.0 * (200 - steps));
}

TEST(FlatObstacle2dEnvTest, TheWayPointBudgetTruncatesWithoutTerminating) {
  FlatObstacle2dEnv env;
  ASSERT_TRUE(env.Reset({0.05, 0.05, 0.6}).ok());
  const float up[2] = {0.0f, 1.0f}, down[2] = {0.0f, -1.0f};
  FlatStep s;
  for (int i = 0; i < 100 && !s.done(); ++i) s = env.Step(i % 4 < 2 ? up : down);
  EXPECT_TRUE(s.truncated);
  EXPECT_FALSE(s.terminal);
  EXPECT_EQ(env.world().steps(), 200);
  EXPECT_EQ(env.outcome(), tasks::Outcome::kTimeout);
}

TEST(FlatObstacle2dEnvTest, AnObservedBudgetIsSeenAndEndsAsATerminal) {
  FlatObstacle2dEnv env(/*budget_observed=*/true);
  ASSERT_EQ(env.obs_dim(), 6);
  ASSERT_TRUE(env.Reset({0.05, 0.05, 0.6}).ok());
  float obs[6];
  env.Observe(obs);
  EXPECT_FLOAT_EQ(obs[5], 1.0f);
  const float up[2] = {0.0f, 1.0f}, down[2] = {0.0f, -1.0f};
  FlatStep s = env.Step(up);  // 0.05 up: 5 way-points
  env.Observe(obs);
  EXPECT_FLOAT_EQ(obs[5], 195.0f / 200.0f);
  EXPECT_FLOAT_EQ(obs[4], 0.10f);
  for (int i = 1; i < 100 && !s.done(); ++i) s = env.Step(i % 4 < 2 ? up : down);
  EXPECT_TRUE(s.terminal);
  EXPECT_FALSE(s.truncated);
  env.Observe(obs);
  EXPECT_FLOAT_EQ(obs[5], 0.0f);
  EXPECT_EQ(env.outcome(), tasks::Outcome::kTimeout);
}

TEST(FlatObstacle2dEnvTest, PushingAgainstTheWorkspaceEdgeStillSpendsBudget) {
  FlatObstacle2dEnv env;
  ASSERT_TRUE(env.Reset({0.05, 0.05, 0.6}).ok());
  const float down[2] = {0.0f, -1.0f};
  FlatStep s;
  int n = 0;
  while (!s.done() && n < 1000) {
    s = env.Step(down);
    ++n;
  }
  EXPECT_TRUE(s.truncated);
  EXPECT_LT(n, 205);
  EXPECT_EQ(env.world().position().z, 0.0);
}

}  // namespace
}  // namespace btrl::sim
