// BridgeRobot against a fake transport and a manual clock: silence and stale states are refused
// with the age in the message, commands carry increasing sequences, and SafeRobot's stops reach
// the robot through the bridge as stop messages.
#include "workers/robot/bridge_robot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "workers/robot/safe_robot.h"

namespace btrl::robot {
namespace {

using ::testing::HasSubstr;

class FakeTransport final : public BridgeTransport {
 public:
  Status SendCommand(uint64_t seq, int64_t stamp, const CartesianCommand& c) override {
    commands.push_back({seq, stamp, c});
    return Status::Ok();
  }
  Status SendStop(uint64_t seq, int64_t, const std::string& reason) override {
    stops.push_back({seq, reason});
    return Status::Ok();
  }
  Status SendPlacement(uint64_t seq, double length, double, Vec2) override {
    placements.push_back({seq, length});
    return Status::Ok();
  }
  struct Sent {
    uint64_t seq;
    int64_t stamp;
    CartesianCommand c;
  };
  std::vector<Sent> commands;
  std::vector<std::pair<uint64_t, std::string>> stops;
  std::vector<std::pair<uint64_t, double>> placements;
};

class BridgeRobotTest : public ::testing::Test {
 protected:
  BridgeRobotTest() : bridge_(transport_, clock_, {.robot_id = "r1", .max_state_age_micros = 50000}) {
    clock_.SetMicros(10000000);
  }
  // A state sample arriving now.
  void Arrive(Vec2 position, Vec2 force = {}, uint64_t echoed = 0, int64_t echoed_stamp = 0) {
    BridgeState s;
    s.state.position = position;
    s.state.force = force;
    s.state.stamp_micros = 777;  // the robot's clock: unrelated to ours
    s.sequence = ++seq_;
    s.command_sequence = echoed;
    s.command_stamp_micros = echoed_stamp;
    bridge_.OnState(s);
  }
  FakeTransport transport_;
  ManualClock clock_;
  BridgeRobot bridge_;
  uint64_t seq_ = 0;
};

TEST_F(BridgeRobotTest, NoStateYetIsUnavailable) {
  auto s = bridge_.State();
  EXPECT_EQ(s.status().code(), StatusCode::kUnavailable);
  EXPECT_THAT(s.status().message(), HasSubstr("no state from robot 'r1' yet"));
  EXPECT_FALSE(bridge_.alive());
  EXPECT_EQ(bridge_.state_age_micros(), -1);
}

TEST_F(BridgeRobotTest, AFreshStateIsStampedWithItsArrivalTime) {
  Arrive({0.1, 0.02});
  clock_.AdvanceMicros(3000);
  auto s = bridge_.State();
  ASSERT_TRUE(s.ok()) << s.status();
  EXPECT_DOUBLE_EQ(s->position.x, 0.1);
  EXPECT_EQ(s->stamp_micros, 10000000);  // arrival, on our clock
  EXPECT_EQ(bridge_.robot_stamp_micros(), 777);
  EXPECT_EQ(bridge_.state_age_micros(), 3000);
  EXPECT_TRUE(bridge_.alive());
}

TEST_F(BridgeRobotTest, AStateOlderThanTheLimitIsRefusedNamingItsAge) {
  Arrive({0.1, 0.02});
  clock_.AdvanceMicros(50000);
  EXPECT_TRUE(bridge_.State().ok());  // exactly at the limit
  clock_.AdvanceMicros(162300);
  auto s = bridge_.State();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kUnavailable);
  EXPECT_THAT(s.status().message(), HasSubstr("robot bridge is silent"));
  EXPECT_THAT(s.status().message(), HasSubstr("212.3 ms ago"));
  EXPECT_THAT(s.status().message(), HasSubstr("limit is 50.0 ms"));
  EXPECT_FALSE(bridge_.alive());
  // A state arriving again revives it.
  Arrive({0.1, 0.02});
  EXPECT_TRUE(bridge_.State().ok());
}

TEST_F(BridgeRobotTest, ACommandOnASilentBridgeIsRefusedAndTurnedIntoAStop) {
  Status c = bridge_.Command({.goal = {0.2, 0.02}});
  EXPECT_EQ(c.code(), StatusCode::kUnavailable);
  EXPECT_TRUE(transport_.commands.empty());
  ASSERT_EQ(transport_.stops.size(), 1u);
  EXPECT_THAT(transport_.stops[0].second, HasSubstr("silent"));
}

TEST_F(BridgeRobotTest, CommandsCarryIncreasingSequencesSharedWithStops) {
  Arrive({0.1, 0.02});
  ASSERT_TRUE(bridge_.Command({.goal = {0.2, 0.02}}).ok());
  bridge_.Stop();
  ASSERT_TRUE(bridge_.Command({.goal = {0.21, 0.02}}).ok());
  ASSERT_EQ(transport_.commands.size(), 2u);
  ASSERT_EQ(transport_.stops.size(), 1u);
  EXPECT_EQ(transport_.commands[0].seq, 1u);
  EXPECT_EQ(transport_.stops[0].first, 2u);
  EXPECT_EQ(transport_.commands[1].seq, 3u);
  EXPECT_EQ(transport_.commands[0].stamp, 10000000);
  EXPECT_DOUBLE_EQ(transport_.commands[1].c.goal.x, 0.21);
}

TEST_F(BridgeRobotTest, OutOfOrderStatesAreDroppedAndADriverRestartIsAccepted) {
  Arrive({0.1, 0.02});
  Arrive({0.2, 0.02});
  BridgeState old;
  old.state.position = {0.0, 0.0};
  old.sequence = 1 + 0;  // restart: accepted
  bridge_.OnState(old);
  EXPECT_DOUBLE_EQ(bridge_.State()->position.x, 0.0);
  BridgeState late;
  late.sequence = 1;  // after the restart's 1, still a restart marker: accepted
  late.state.position = {0.05, 0};
  bridge_.OnState(late);
  BridgeState s5;
  s5.sequence = 5;
  s5.state.position = {0.3, 0};
  bridge_.OnState(s5);
  BridgeState s4;
  s4.sequence = 4;
  s4.state.position = {0.4, 0};
  bridge_.OnState(s4);  // reordered: dropped
  EXPECT_DOUBLE_EQ(bridge_.State()->position.x, 0.3);
  EXPECT_EQ(bridge_.states_dropped(), 1u);
}

TEST_F(BridgeRobotTest, ARestartedDriverWhoseFirstSamplesWereLostIsAcceptedAfterSilence) {
  for (int i = 0; i < 100; ++i) Arrive({0.1, 0.02});
  clock_.AdvanceMicros(500000);  // the driver died
  BridgeState s;
  s.sequence = 7;  // the restarted driver's samples 1..6 were lost (best effort)
  s.state.position = {0.05, 0.025};
  bridge_.OnState(s);
  auto st = bridge_.State();
  ASSERT_TRUE(st.ok()) << st.status();
  EXPECT_DOUBLE_EQ(st->position.x, 0.05);
  s.sequence = 8;
  s.state.position = {0.06, 0.025};
  bridge_.OnState(s);
  EXPECT_DOUBLE_EQ(bridge_.State()->position.x, 0.06);
}

TEST_F(BridgeRobotTest, RoundTripLatencyIsMeasuredOncePerEchoedCommand) {
  Arrive({0.1, 0.02});
  ASSERT_TRUE(bridge_.Command({.goal = {0.2, 0.02}}).ok());
  const int64_t sent = transport_.commands[0].stamp;
  clock_.AdvanceMicros(1500);
  Arrive({0.1, 0.02}, {}, 1, sent);
  clock_.AdvanceMicros(1000);
  Arrive({0.1, 0.02}, {}, 1, sent);  // the same echo again: not a new round trip
  EXPECT_EQ(bridge_.TakeLatencies(), std::vector<int64_t>{1500});
  EXPECT_TRUE(bridge_.TakeLatencies().empty());
}

TEST_F(BridgeRobotTest, StatusExpires) {
  bridge_.OnStatus({.safety = BridgeSafety::kOk, .box_length = 0.155, .placement_sequence = 3});
  ASSERT_TRUE(bridge_.status().has_value());
  EXPECT_DOUBLE_EQ(bridge_.status()->box_length, 0.155);
  clock_.AdvanceMicros(1000001);
  EXPECT_FALSE(bridge_.status().has_value());
}

TEST_F(BridgeRobotTest, PlaceBoxSendsIncreasingSequences) {
  const uint64_t first = *bridge_.PlaceBox(0.155, 0.05, {0.05, 0.025});
  EXPECT_EQ(*bridge_.PlaceBox(0.122, 0.015, {0.05, 0.025}), first + 1);
  FakeTransport other_transport;
  BridgeRobot other(other_transport, clock_);  // another worker: not the same numbers
  EXPECT_NE(*other.PlaceBox(0.155, 0.05, {0.05, 0.025}), first);
  ASSERT_EQ(transport_.placements.size(), 2u);
  EXPECT_DOUBLE_EQ(transport_.placements[1].second, 0.122);
}

TEST_F(BridgeRobotTest, KeepAliveRepeatsTheCommandInForceUntilAStop) {
  Arrive({0.1, 0.02});
  ASSERT_TRUE(bridge_.Command({.goal = {0.2, 0.03}}).ok());
  bridge_.KeepAlive(100000);
  EXPECT_EQ(transport_.commands.size(), 1u);  // sent just now
  clock_.AdvanceMicros(40000);
  Arrive({0.1, 0.02});
  clock_.AdvanceMicros(40000);
  Arrive({0.1, 0.02});
  clock_.AdvanceMicros(40000);
  Arrive({0.1, 0.02});
  bridge_.KeepAlive(100000);
  ASSERT_EQ(transport_.commands.size(), 2u);
  EXPECT_DOUBLE_EQ(transport_.commands[1].c.goal.z, 0.03);
  EXPECT_GT(transport_.commands[1].seq, transport_.commands[0].seq);
  bridge_.Stop();
  clock_.AdvanceMicros(200000);
  Arrive({0.1, 0.02});
  bridge_.KeepAlive(100000);
  EXPECT_EQ(transport_.commands.size(), 2u);  // nothing in force after the stop
}

// SafeRobot over the bridge, as the hardware worker stacks them.
class SafeBridgeTest : public BridgeRobotTest {
 protected:
  SafeBridgeTest() : safe_(bridge_, clock_) {}
  SafeRobot safe_;
};

TEST_F(SafeBridgeTest, AGoalOutsideTheWorkspaceIsNeverSentAndStopsTheRobot) {
  Arrive({0.1, 0.02});
  Status s = safe_.Command({.goal = {0.1, 0.55}});
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_THAT(s.message(), HasSubstr("outside the workspace"));
  EXPECT_TRUE(transport_.commands.empty());
  ASSERT_FALSE(transport_.stops.empty());
  EXPECT_TRUE(safe_.tripped());
}

TEST_F(SafeBridgeTest, AForceSpikeInTheStreamStopsTheRobot) {
  Arrive({0.1, 0.02});
  ASSERT_TRUE(safe_.State().ok());
  ASSERT_TRUE(safe_.Command({.goal = {0.2, 0.02}}).ok());
  Arrive({0.1, 0.02}, {-35.0, 2.0});
  auto s = safe_.State();
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("force 35.06 N exceeds the limit 30.00 N"));
  ASSERT_EQ(transport_.stops.size(), 1u);
  EXPECT_GT(transport_.stops[0].first, transport_.commands.back().seq);  // after the last command
  // Latched: nothing more goes out.
  EXPECT_FALSE(safe_.Command({.goal = {0.2, 0.02}}).ok());
  EXPECT_EQ(transport_.commands.size(), 1u);
}

TEST_F(SafeBridgeTest, AStaleStateFailsWithTheBridgesReasonAndTheMotionIsStopped) {
  Arrive({0.1, 0.02});
  ASSERT_TRUE(safe_.Command({.goal = {0.2, 0.02}}).ok());
  clock_.AdvanceMicros(120000);
  auto s = safe_.State();
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.status().code(), StatusCode::kUnavailable);
  EXPECT_THAT(s.status().message(), HasSubstr("120.0 ms ago"));
  // The next command (what a motion's next tick does) is refused and becomes a stop.
  EXPECT_FALSE(safe_.Command({.goal = {0.21, 0.02}}).ok());
  EXPECT_EQ(transport_.commands.size(), 1u);
  EXPECT_FALSE(transport_.stops.empty());
}

}  // namespace
}  // namespace btrl::robot
