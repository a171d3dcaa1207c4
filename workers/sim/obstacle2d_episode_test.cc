// Whole obstacle2d episodes through the built-in tree, the Bullet world and the task nodes, with
// rewards and outcomes checked against values computed by hand from SPEC.md §2.1.
#include <gtest/gtest.h>

#include <vector>

#include "core/tasks/obstacle2d_rules.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/obstacle2d_world.h"
#include "workers/sim/task.h"

namespace btrl::sim {
namespace {

namespace o2d = tasks::obstacle2d;

// The reward of the way-points from `from` to `to`, interpolated as the nodes do.
double SegmentReward(const o2d::Obstacle& o, o2d::Vec2 from, o2d::Vec2 to, int* steps) {
  const int n = o2d::WaypointCount(o2d::Norm(to - from));
  double r = 0;
  for (int k = 1; k <= n; ++k) {
    const o2d::Vec2 p = o2d::Waypoint(from, to, k, n);
    r += o2d::WaypointReward(p, o2d::DistanceToObstacle(o, p));
  }
  *steps += n;
  return r;
}

struct EpisodeRun {
  rollout::EpisodeSummary summary;
  double episode_return;
  std::vector<WaypointRecord> trace;
};

EpisodeRun RunWithTheta(const tasks::Context& c, std::vector<double> theta, int k = 3,
                        const std::string& name = "obstacle2d") {
  auto task = MakeTask({.name = name, .num_actions = k});
  EXPECT_TRUE(task.ok()) << task.status();
  auto world_base = (*task)->NewWorld();
  auto* world = static_cast<Obstacle2dWorld*>(world_base.get());
  world->set_record_trace(true);
  EXPECT_TRUE(world->Reset(c).ok());
  rollout::FixedThetaSource source((*task)->tree().parameter_space(), std::move(theta));
  auto inst = (*task)->tree().Instantiate({.host = world, .params = &source, .clock = &world->clock()});
  EXPECT_TRUE(inst.ok()) << inst.status();
  auto summary = rollout::RunEpisode(**inst, *world);
  EXPECT_TRUE(summary.ok()) << summary.status();
  return {*summary, world->episode_return(), world->trace()};
}

const tasks::Context kContext{0.2, 0.1, 0.4};  // h_o, w_o, x_o
const o2d::Obstacle kObstacle{0.2, 0.1, 0.4};

TEST(Obstacle2dEpisodeTest, AStraightPathCollidesAtTheObstacleFace) {
  // theta = 0: the three MoveRelatives add no way-point and MoveTo(G) runs along z = 0.05. The
  // way-point x = 0.39 is exactly 0.01 away (not touching); x = 0.40 is on the face.
  const EpisodeRun run = RunWithTheta(kContext, std::vector<double>(6, 0.0));
  EXPECT_EQ(run.summary.outcome, tasks::Outcome::kCollision);
  ASSERT_EQ(run.summary.steps, 40);
  EXPECT_NEAR(run.trace.back().p.x, 0.40, 1e-12);
  double expected = 0;
  for (int k = 1; k <= 40; ++k) {
    const o2d::Vec2 p{k / 100.0, 0.05};
    expected += o2d::WaypointReward(p, o2d::DistanceToObstacle(kObstacle, p));
  }
  EXPECT_NEAR(run.episode_return, expected, 1e-9);
  EXPECT_LT(run.episode_return, -500);  // approaching the face is heavily penalised
}

TEST(Obstacle2dEpisodeTest, APathOverTheObstacleSucceedsWithItsExactReturn) {
  // Up-right to (0.3, 0.3), right to (0.6, 0.3), down-right to (0.8, 0.05), then MoveTo G.
  const EpisodeRun run = RunWithTheta(kContext, {0.3, 0.25, 0.3, 0.0, 0.2, -0.25});
  ASSERT_EQ(run.summary.outcome, tasks::Outcome::kSuccess);
  int steps = 0;
  double expected = SegmentReward(kObstacle, o2d::kStart, {0.3, 0.3}, &steps);
  expected += SegmentReward(kObstacle, {0.3, 0.3}, {0.6, 0.3}, &steps);
  expected += SegmentReward(kObstacle, {0.6, 0.3}, {0.8, 0.05}, &steps);
  expected += SegmentReward(kObstacle, {0.8, 0.05}, o2d::kGoal, &steps);
  EXPECT_EQ(steps, 40 + 30 + 33 + 20);
  EXPECT_EQ(run.summary.steps, steps);
  expected += 30.0 * (200 - steps);  // w_s * r_s = 30 * 77
  EXPECT_NEAR(run.episode_return, expected, 1e-6);
  EXPECT_EQ(run.trace.back().p.x, 1.0);
  EXPECT_EQ(run.trace.back().p.z, 0.05);
}

TEST(Obstacle2dEpisodeTest, AMotionIsClampedAtTheWorkspaceEdge) {
  // Two +0.5 climbs from z = 0.05: the second target z = 1.05 is clamped to 1.0 (45 way-points,
  // not 50); then a move back down and MoveTo G.
  const EpisodeRun run = RunWithTheta({0.05, 0.05, 0.6}, {0.0, 0.5, 0.0, 0.5, 0.5, -0.5});
  ASSERT_GE(run.trace.size(), 95u);
  EXPECT_EQ(run.trace[49].p.z, 0.55);
  EXPECT_EQ(run.trace[94].p.z, 1.0);  // way-point 95 = 50 + 45 ends on the edge
  EXPECT_NEAR(run.trace[95].p.z, 1.0 - 0.5 / 71, 1e-12);  // next motion starts from z = 1.0
  for (const auto& w : run.trace) EXPECT_LE(w.p.z, 1.0);
}

TEST(Obstacle2dEpisodeTest, APathPastTwoHundredWayPointsTimesOut) {
  // Three diagonal 0.5 x 0.5 moves need 71 way-points each: the 201st is never executed.
  const EpisodeRun run = RunWithTheta({0.05, 0.05, 0.6}, {-0.5, 0.5, 0.5, -0.5, -0.5, 0.5});
  EXPECT_EQ(run.summary.outcome, tasks::Outcome::kTimeout);
  EXPECT_EQ(run.summary.steps, 200);
  EXPECT_EQ(run.trace.size(), 200u);
  double expected = 0;
  for (const auto& w : run.trace) expected += w.reward;
  EXPECT_NEAR(run.episode_return, expected, 1e-9);  // no completion reward
}

TEST(Obstacle2dEpisodeTest, AnObservedBudgetIsTheFractionOfWayPointsLeft) {
  auto task = MakeTask({.name = "obstacle2d-forbidden", .num_actions = 5, .bt_budget_observed = true});
  ASSERT_TRUE(task.ok()) << task.status();
  auto world = (*task)->NewWorld();
  ASSERT_EQ(world->state_dim(), 3);
  EXPECT_EQ(world->StateNames().back(), "budget_left");
  auto* w = static_cast<Obstacle2dWorld*>(world.get());
  ASSERT_TRUE(w->Reset(kContext).ok());
  float x[3];
  w->State(x);
  EXPECT_EQ(x[2], 1.0f);
  for (int k = 1; k <= 50; ++k) ASSERT_TRUE(w->ExecuteWaypoint({o2d::kStart.x + 0.001 * k, o2d::kStart.z}));
  w->State(x);
  EXPECT_FLOAT_EQ(x[0], static_cast<float>(o2d::kStart.x + 0.05));
  EXPECT_EQ(x[2], 0.75f);
  auto plain = MakeTask({.name = "obstacle2d-forbidden", .num_actions = 5});
  ASSERT_TRUE(plain.ok());
  EXPECT_EQ((*plain)->NewWorld()->state_dim(), 2);  // SPEC.md §2.1's state: x, z
}

TEST(Obstacle2dEpisodeTest, EnteringTheForbiddenBandFailsTheForbiddenVariant) {
  // Band above the obstacle: x in [0.4, 0.5], z in (0.2, 0.3]. Climb to z = 0.25, then go right.
  const std::vector<double> theta{0.305, 0.2, 0.3, 0.0, 0.2, -0.2, 0.1, 0.0};
  const EpisodeRun run = RunWithTheta(kContext, theta, 4, "obstacle2d-forbidden");
  EXPECT_EQ(run.summary.outcome, tasks::Outcome::kForbidden);
  // The second motion starts at (0.305, 0.25) after 37 way-points; its 10th, x = 0.405, is the
  // first inside the band.
  EXPECT_EQ(run.summary.steps, 37 + 10);
  EXPECT_NEAR(run.trace.back().p.x, 0.405, 1e-9);
  // The same path is fine without the band.
  const EpisodeRun plain = RunWithTheta(kContext, theta, 4, "obstacle2d");
  EXPECT_EQ(plain.summary.outcome, tasks::Outcome::kSuccess);
}

TEST(Obstacle2dEpisodeTest, OutOfRangeContextIsRejectedByTheWorld) {
  Obstacle2dWorld world;
  Status s = world.Reset({0.7, 0.1, 0.4});
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_NE(s.message().find("h_o"), std::string::npos);
}

// A policy that returns scripted actions in [-1, 1].
class ScriptedPolicy : public rollout::Policy {
 public:
  explicit ScriptedPolicy(std::vector<std::vector<float>> actions) : actions_(std::move(actions)) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    observations.emplace_back(obs.begin(), obs.end());
    const auto& a = actions_.at(next_++);
    std::copy(a.begin(), a.end(), action.begin());
    return Status::Ok();
  }
  std::vector<std::vector<float>> observations;

 private:
  std::vector<std::vector<float>> actions_;
  size_t next_ = 0;
};

TEST(Obstacle2dEpisodeTest, StepBasedTransitionsSplitTheReturnByAction) {
  auto task = MakeTask({.name = "obstacle2d"});
  ASSERT_TRUE(task.ok());
  auto world = (*task)->NewWorld();
  ASSERT_TRUE(world->Reset(kContext).ok());
  const bt::ParameterSpace& space = (*task)->tree().parameter_space();
  rollout::StepBasedSource source(space, 3, 2);
  // Actions in [-1, 1] map to [-0.5, 0.5] (a / 2, exact for these values): up-right to
  // (0.25, 0.3), right to (0.625, 0.3), down-right to (0.75, 0.05), then MoveTo G.
  ScriptedPolicy policy({{0.5f, 0.5f}, {0.75f, 0.0f}, {0.25f, -0.5f}});
  source.BeginEpisode(world.get(), &policy);
  auto inst = (*task)->tree().Instantiate({.host = world.get(), .params = &source, .clock = &world->clock()});
  ASSERT_TRUE(inst.ok());
  auto summary = rollout::RunEpisode(**inst, *world);
  ASSERT_TRUE(summary.ok());
  ASSERT_TRUE(source.EndEpisode().ok());
  ASSERT_EQ(summary->outcome, tasks::Outcome::kSuccess);
  const auto& tr = source.transitions();
  ASSERT_EQ(tr.size(), 3u);
  // Observations: [h_o, w_o, x_o, i, x, z].
  EXPECT_EQ(policy.observations[0], (std::vector<float>{0.2f, 0.1f, 0.4f, 1.0f, 0.0f, 0.05f}));
  EXPECT_FLOAT_EQ(policy.observations[1][3], 2.0f);
  EXPECT_FLOAT_EQ(policy.observations[1][4], 0.25f);
  EXPECT_FLOAT_EQ(policy.observations[1][5], 0.3f);
  EXPECT_EQ(tr[0].next_obs, policy.observations[1]);
  EXPECT_FALSE(tr[0].terminal);
  EXPECT_TRUE(tr[2].terminal);
  int steps = 0;
  const double r1 = SegmentReward(kObstacle, o2d::kStart, {0.25, 0.3}, &steps);
  const double r2 = SegmentReward(kObstacle, {0.25, 0.3}, {0.625, 0.3}, &steps);
  double r3 = SegmentReward(kObstacle, {0.625, 0.3}, {0.75, 0.05}, &steps);
  r3 += SegmentReward(kObstacle, {0.75, 0.05}, o2d::kGoal, &steps);
  ASSERT_EQ(steps, 36 + 38 + 28 + 25);
  EXPECT_NEAR(tr[0].reward, r1, 1e-9);
  EXPECT_NEAR(tr[1].reward, r2, 1e-9);
  // The last transition carries AN 3's way-points, MoveTo's and the completion reward.
  EXPECT_NEAR(tr[2].reward, r3 + 30.0 * (200 - steps), 1e-9);
}

TEST(Obstacle2dEpisodeTest, OneHotIndexObservationsMarkTheRunningAction) {
  auto task = MakeTask({.name = "obstacle2d"});
  ASSERT_TRUE(task.ok());
  auto world = (*task)->NewWorld();
  ASSERT_TRUE(world->Reset(kContext).ok());
  rollout::StepBasedSource source((*task)->tree().parameter_space(), 3, 2, rollout::IndexEncoding::kOneHot);
  EXPECT_EQ(source.obs_dim(), 3 + 3 + 2);
  ScriptedPolicy policy({{0.5f, 0.5f}, {0.75f, 0.0f}, {0.25f, -0.5f}});
  source.BeginEpisode(world.get(), &policy);
  auto inst = (*task)->tree().Instantiate({.host = world.get(), .params = &source, .clock = &world->clock()});
  ASSERT_TRUE(inst.ok());
  ASSERT_TRUE(rollout::RunEpisode(**inst, *world).ok());
  ASSERT_TRUE(source.EndEpisode().ok());
  EXPECT_EQ(policy.observations[0], (std::vector<float>{0.2f, 0.1f, 0.4f, 1, 0, 0, 0.0f, 0.05f}));
  EXPECT_EQ(std::vector<float>(policy.observations[2].begin() + 3, policy.observations[2].begin() + 6),
            (std::vector<float>{0, 0, 1}));
  // After the last AN there is no next one: all zeros.
  EXPECT_EQ(std::vector<float>(source.transitions()[2].next_obs.begin() + 3,
                               source.transitions()[2].next_obs.begin() + 6),
            (std::vector<float>{0, 0, 0}));
}

}  // namespace
}  // namespace btrl::sim
