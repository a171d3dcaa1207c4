#include "core/tasks/obstacle2d_rules.h"

#include <gtest/gtest.h>

namespace btrl::tasks::obstacle2d {
namespace {

TEST(Obstacle2dRulesTest, GoalRewardPeaksAtTheGoal) {
  EXPECT_NEAR(GoalReward(kGoal), 22.8916680886, 1e-9);  // 50 exp(-0.78125)
  EXPECT_NEAR(GoalReward({0.0, 0.05}), 1.0057897013, 1e-9);  // 50 exp(-3.90625), 1 m away
}

TEST(Obstacle2dRulesTest, CollisionPenaltyAtContactAndAtTenCentimetres) {
  EXPECT_NEAR(CollisionReward(0.0), -238.0952381, 1e-6);
  EXPECT_NEAR(CollisionReward(0.1), -12.6796, 1e-4);
}

TEST(Obstacle2dRulesTest, WaypointCountIsExactForMultiplesOfTheSpacing) {
  EXPECT_EQ(WaypointCount(0.0), 0);
  EXPECT_EQ(WaypointCount(0.05), 5);
  EXPECT_EQ(WaypointCount(0.3), 30);
  EXPECT_EQ(WaypointCount(0.0501), 6);
  EXPECT_EQ(WaypointCount(1e-6), 1);
}

TEST(Obstacle2dRulesTest, LastWaypointLandsExactlyOnTheTarget) {
  const Vec2 from{0.1, 0.2}, to{0.4, 0.33};
  const Vec2 last = Waypoint(from, to, 7, 7);
  EXPECT_EQ(last.x, to.x);
  EXPECT_EQ(last.z, to.z);
  EXPECT_NEAR(Waypoint(from, to, 1, 2).x, 0.25, 1e-15);
}

TEST(Obstacle2dRulesTest, ClampKeepsTargetsInTheWorkspace) {
  const Vec2 p = ClampToWorkspace({1.7, -0.2});
  EXPECT_EQ(p.x, 1.5);
  EXPECT_EQ(p.z, 0.0);
}

TEST(Obstacle2dRulesTest, DistanceToTheRectangleIsZeroInsideAndEuclideanOutside) {
  const Obstacle o{0.3, 0.1, 0.4};
  EXPECT_EQ(DistanceToObstacle(o, {0.45, 0.1}), 0.0);
  EXPECT_NEAR(DistanceToObstacle(o, {0.45, 0.35}), 0.05, 1e-12);  // above the top
  EXPECT_NEAR(DistanceToObstacle(o, {0.3, 0.1}), 0.1, 1e-12);     // left of it
  EXPECT_NEAR(DistanceToObstacle(o, {0.53, 0.34}), 0.05, 1e-12);  // off the top-right corner
}

TEST(Obstacle2dRulesTest, CompletionRewardCountsWayPointsLeft) {
  EXPECT_EQ(CompletionReward(110), 2700.0);
  EXPECT_EQ(CompletionReward(200), 0.0);
}

TEST(Obstacle2dRulesTest, ForbiddenBandIsOpenBelowAndClosedAbove) {
  const Obstacle o{0.2, 0.1, 0.4};
  EXPECT_FALSE(InForbiddenRegion(o, {0.45, 0.2}));
  EXPECT_TRUE(InForbiddenRegion(o, {0.45, 0.2001}));
  EXPECT_TRUE(InForbiddenRegion(o, {0.45, 0.3}));
  EXPECT_FALSE(InForbiddenRegion(o, {0.45, 0.3001}));
  EXPECT_FALSE(InForbiddenRegion(o, {0.39, 0.25}));
}

}  // namespace
}  // namespace btrl::tasks::obstacle2d
