// The robot bridge over real DDS (shared memory, domain 213): RobotSim in a thread, DdsBridge on
// the worker's side. States stream, a command moves the finger and is echoed, a stop holds it,
// and when the robot goes away the bridge reports silence naming the age and refuses commands.
#include "workers/sim/robot_sim.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "workers/robot/dds_bridge.h"

namespace btrl::sim {
namespace {

using ::testing::HasSubstr;

bool WaitFor(const std::function<bool()>& cond, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (std::chrono::steady_clock::now() < end) {
    if (cond()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return cond();
}

TEST(RobotSimBridgeTest, CommandsMoveTheFingerStopsHoldItAndSilenceIsDetected) {
  RobotSimOptions so;
  so.dds.domain_id = 213;
  so.robot_id = "unit_sim";
  so.report_every_s = 0;
  auto sim = RobotSim::Create(so);
  ASSERT_TRUE(sim.ok()) << sim.status();
  std::atomic<bool> stop_sim{false};
  std::thread loop([&] { (void)(*sim)->Run(&stop_sim); });

  SteadyClock clock;
  robot::DdsBridgeOptions bo;
  bo.dds.domain_id = 213;
  bo.robot_id = "unit_sim";
  bo.worker_id = "unit_worker";
  bo.bridge.max_state_age_micros = 100000;
  auto bridge = robot::DdsBridge::Open(bo, clock);
  ASSERT_TRUE(bridge.ok()) << bridge.status();
  robot::BridgeRobot& r = (*bridge)->robot();

  ASSERT_TRUE(WaitFor([&] { return r.alive() && r.status().has_value(); }, 10)) << "no state from robot-sim";
  auto s0 = r.State();
  ASSERT_TRUE(s0.ok()) << s0.status();
  EXPECT_NEAR(s0->position.x, 0.05, 1e-6);  // the start
  EXPECT_NEAR(r.status()->box_length, 0.155, 1e-9);

  // A goal 2 cm ahead: the impedance controller gets there in well under a second.
  ASSERT_TRUE(r.Command({.goal = {0.07, 0.025}}).ok());
  EXPECT_TRUE(WaitFor([&] { auto s = r.State(); return s.ok() && s->position.x > 0.065; }, 3));
  EXPECT_FALSE(r.TakeLatencies().empty()) << "the command was never echoed";

  // A stop holds where the finger is, although the goal was further on.
  ASSERT_TRUE(r.Command({.goal = {0.15, 0.025}}).ok());
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  r.Stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double held = r.State()->position.x;
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_NEAR(r.State()->position.x, held, 0.002);
  EXPECT_LT(held, 0.14);

  // The robot goes away: within the age limit (plus scheduling) the bridge is silent.
  stop_sim.store(true);
  loop.join();
  EXPECT_TRUE(WaitFor([&] { return !r.alive(); }, 2));
  auto gone = r.State();
  ASSERT_FALSE(gone.ok());
  EXPECT_THAT(gone.status().message(), HasSubstr("the robot bridge is silent: the last state of robot 'unit_sim' arrived"));
  EXPECT_THAT(gone.status().message(), HasSubstr("the limit is 100.0 ms"));
  EXPECT_EQ(r.Command({.goal = {0.1, 0.025}}).code(), StatusCode::kUnavailable);

  const RobotSimReport rep = (*sim)->report();
  EXPECT_GE(rep.commands, 2);
  EXPECT_GE(rep.stops, 1);
  EXPECT_GT(rep.real_time_factor, 0.8);
}

}  // namespace
}  // namespace btrl::sim
