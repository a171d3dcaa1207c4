// SafeRobot against a fake robot: each limit stops the motion, latches and names the violation.
#include "workers/robot/safe_robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace btrl::robot {
namespace {

using ::testing::HasSubstr;

// Records commands and stops; reports whatever state the test sets.
class FakeRobot final : public Robot {
 public:
  StatusOr<RobotState> State() override { return state; }
  Status Command(const CartesianCommand& c) override {
    ++commands;
    last = c;
    return Status::Ok();
  }
  void Stop() override { ++stops; }

  RobotState state;
  CartesianCommand last;
  int commands = 0, stops = 0;
};

class SafeRobotTest : public ::testing::Test {
 protected:
  SafeRobotTest() : safe_(fake_, clock_) {
    clock_.SetMicros(1000000);
    fake_.state.position = {0.1, 0.1};
    fake_.state.stamp_micros = clock_.NowMicros();
  }
  FakeRobot fake_;
  ManualClock clock_;
  SafeRobot safe_;
};

TEST_F(SafeRobotTest, PassesCommandsAndStatesWithinTheLimits) {
  ASSERT_TRUE(safe_.Command({.goal = {0.2, 0.1}}).ok());
  EXPECT_EQ(fake_.commands, 1);
  EXPECT_DOUBLE_EQ(fake_.last.goal.x, 0.2);
  auto s = safe_.State();
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(s->position.x, 0.1);
  EXPECT_FALSE(safe_.tripped());
  EXPECT_EQ(fake_.stops, 0);
}

TEST_F(SafeRobotTest, AGoalOutsideTheWorkspaceStopsAndIsNeverSent) {
  Status s = safe_.Command({.goal = {0.9, 0.1}});
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("outside the workspace"));
  EXPECT_THAT(s.message(), HasSubstr("0.9000"));
  EXPECT_EQ(fake_.commands, 0);
  EXPECT_EQ(fake_.stops, 1);
  EXPECT_TRUE(safe_.tripped());
  // Latched: a valid goal is refused with the first reason, and states fail too.
  Status again = safe_.Command({.goal = {0.2, 0.1}});
  EXPECT_FALSE(again.ok());
  EXPECT_THAT(again.message(), HasSubstr("outside the workspace"));
  EXPECT_FALSE(safe_.State().ok());
  EXPECT_EQ(fake_.commands, 0);
}

TEST_F(SafeRobotTest, CheckGoalTripsWithoutCommanding) {
  EXPECT_TRUE(safe_.CheckGoal({0.2, 0.1}).ok());
  EXPECT_FALSE(safe_.CheckGoal({0.2, 0.5}).ok());
  EXPECT_EQ(fake_.commands, 0);
  EXPECT_EQ(fake_.stops, 1);
  EXPECT_TRUE(safe_.tripped());
}

TEST_F(SafeRobotTest, ANonFiniteGoalIsRefused) {
  EXPECT_FALSE(safe_.Command({.goal = {std::nan(""), 0.1}}).ok());
  EXPECT_TRUE(safe_.tripped());
}

TEST_F(SafeRobotTest, AForceSpikeStopsTheMotion) {
  fake_.state.force = {25.0, 20.0};  // |F| = 32 N > 30 N
  auto s = safe_.State();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("force 32.02 N exceeds the limit 30.00 N"));
  EXPECT_EQ(fake_.stops, 1);
  EXPECT_FALSE(safe_.Command({.goal = {0.2, 0.1}}).ok());
  EXPECT_EQ(fake_.commands, 0);
}

TEST_F(SafeRobotTest, AStaleStateStopsTheMotion) {
  fake_.state.stamp_micros = clock_.NowMicros() - 80000;  // 80 ms old, limit 50 ms
  auto s = safe_.State();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("stale: 80.0 ms old"));
  EXPECT_EQ(fake_.stops, 1);
  EXPECT_TRUE(safe_.tripped());
}

TEST_F(SafeRobotTest, ExcessiveSpeedStopsTheMotion) {
  fake_.state.velocity = {0.6, 0.0};
  auto s = safe_.State();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("speed 0.600 m/s"));
}

TEST_F(SafeRobotTest, RearmClearsATrip) {
  fake_.state.force = {100, 0};
  EXPECT_FALSE(safe_.State().ok());
  fake_.state.force = {0, 0};
  safe_.Rearm();
  EXPECT_FALSE(safe_.tripped());
  EXPECT_TRUE(safe_.reason().empty());
  EXPECT_TRUE(safe_.State().ok());
}

}  // namespace
}  // namespace btrl::robot
