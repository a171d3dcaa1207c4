// Tick-by-tick specs of the decorators and built-in leaves, against BehaviorTree.CPP v4 semantics.
// Timeout and Delay run on a ManualClock.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using testing::F;
using testing::Harness;
using testing::R;
using testing::S;

TEST(InverterTest, SwapsSuccessAndFailureAndPassesRunning) {
  Harness h;
  h.host.Script("A", {R, S, F});
  auto tree = h.Make(R"(<Inverter><Act name="A"/></Inverter>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(tree->Tick(), S);  // the child was reset, so it started again
  EXPECT_EQ(h.host.counters("A").starts, 2);
}

TEST(ForceSuccessTest, TurnsFailureIntoSuccess) {
  Harness h;
  h.host.Script("A", {R, F});
  auto tree = h.Make(R"(<ForceSuccess><Act name="A"/></ForceSuccess>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
}

TEST(ForceFailureTest, TurnsSuccessIntoFailure) {
  Harness h;
  auto tree = h.Make(R"(<ForceFailure><Act name="A"/></ForceFailure>)");
  EXPECT_EQ(tree->Tick(), F);
}

TEST(AlwaysSuccessTest, BuiltInLeavesReturnTheirConstant) {
  Harness h;
  auto tree = h.Make(R"(<Sequence><AlwaysSuccess/><Inverter><AlwaysFailure/></Inverter></Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
}

TEST(RetryUntilSuccessfulTest, RetriesARunningChildWithinTheSameTick) {
  Harness h;
  h.host.Script("A", {R, F, R, S});
  auto tree = h.Make(R"(<RetryUntilSuccessful num_attempts="3"><Act name="A"/></RetryUntilSuccessful>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);  // A fails after running: restarted at once, running again
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:running", "A:start"));
  EXPECT_EQ(tree->Tick(), S);
}

TEST(RetryUntilSuccessfulTest, FailsAfterNumAttemptsYieldingBetweenInstantFailures) {
  Harness h;
  h.host.Script("C", {F});
  auto tree = h.Make(R"(<RetryUntilSuccessful num_attempts="3"><Cond name="C"/></RetryUntilSuccessful>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(h.host.counters("C").calls, 3);
  // The count starts over after failing.
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(h.host.counters("C").calls, 4);
}

TEST(RetryUntilSuccessfulTest, SucceedsOnTheFirstSuccessAndResetsTheCount) {
  Harness h;
  h.host.Script("C", {F, S, F, F, S});
  auto tree = h.Make(R"(<RetryUntilSuccessful num_attempts="3"><Cond name="C"/></RetryUntilSuccessful>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);  // a fresh budget of 3 attempts
}

TEST(RetryUntilSuccessfulTest, MinusOneRetriesForever) {
  Harness h;
  h.host.Script("C", {F});
  auto tree = h.Make(R"(<RetryUntilSuccessful num_attempts="-1"><Cond name="C"/></RetryUntilSuccessful>)");
  for (int i = 0; i < 50; ++i) ASSERT_EQ(tree->Tick(), R);
}

TEST(RepeatTest, SucceedsAfterNumCyclesSuccesses) {
  Harness h;
  auto tree = h.Make(R"(<Repeat num_cycles="3"><Sync name="A"/></Repeat>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(h.host.counters("A").starts, 3);
}

TEST(RepeatTest, RestartsARunningChildWithinTheSameTick) {
  Harness h;
  h.host.Script("A", {R, S, R, S});
  auto tree = h.Make(R"(<Repeat num_cycles="2"><Act name="A"/></Repeat>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:running", "A:start"));
  EXPECT_EQ(tree->Tick(), S);
}

TEST(RepeatTest, FailsOnTheFirstFailure) {
  Harness h;
  h.host.Script("A", {S, F});
  auto tree = h.Make(R"(<Repeat num_cycles="5"><Sync name="A"/></Repeat>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
}

TEST(RepeatTest, ZeroCyclesSucceedsWithoutTickingTheChild) {
  Harness h;
  auto tree = h.Make(R"(<Repeat num_cycles="0"><Sync name="A"/></Repeat>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(h.host.counters("A").calls, 0);
}

TEST(KeepRunningUntilFailureTest, RunsUntilTheChildFails) {
  Harness h;
  h.host.Script("A", {S, S, F});
  auto tree = h.Make(R"(<KeepRunningUntilFailure><Sync name="A"/></KeepRunningUntilFailure>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
}

TEST(TimeoutTest, HaltsTheChildAndFailsOnceMsecElapsed) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<Timeout msec="100"><Act name="A"/></Timeout>)");
  EXPECT_EQ(tree->Tick(), R);  // t = 0: timer starts
  h.clock.AdvanceMicros(99'999);
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(1);
  EXPECT_EQ(tree->Tick(), F);  // t = 100 ms: halted without being ticked
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:running", "A:halt"));
}

TEST(TimeoutTest, PassesTheResultThroughWhenTheChildIsInTime) {
  Harness h;
  h.host.Script("A", {R, S, R});
  auto tree = h.Make(R"(<Timeout msec="100"><Act name="A"/></Timeout>)");
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(50'000);
  EXPECT_EQ(tree->Tick(), S);
  // The timer restarts with the next run.
  h.clock.AdvanceMicros(80'000);
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(80'000);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(h.host.counters("A").halts, 0);
}

TEST(TimeoutTest, ZeroMsecNeverTimesOut) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<Timeout msec="0"><Act name="A"/></Timeout>)");
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(3'600'000'000);
  EXPECT_EQ(tree->Tick(), R);
}

TEST(TimeoutTest, HaltingResetsTheTimer) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<Timeout msec="100"><Act name="A"/></Timeout>)");
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(90'000);
  tree->Halt();
  EXPECT_EQ(tree->Tick(), R);  // a new timer from here
  h.clock.AdvanceMicros(90'000);
  EXPECT_EQ(tree->Tick(), R);
}

TEST(DelayTest, RunsTheChildOnlyAfterDelayMsec) {
  Harness h;
  auto tree = h.Make(R"(<Delay delay_msec="50"><Act name="A"/></Delay>)");
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(49'000);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(h.host.counters("A").calls, 0);
  h.clock.AdvanceMicros(1'000);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(h.host.counters("A").starts, 1);
  // The next run waits again.
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(h.host.counters("A").starts, 1);
}

TEST(DelayTest, ZeroDelayTicksTheChildAtOnce) {
  Harness h;
  auto tree = h.Make(R"(<Delay delay_msec="0"><Act name="A"/></Delay>)");
  EXPECT_EQ(tree->Tick(), S);
}

TEST(SubTreeTest, ActsAsItsTreesRootInsideAReactiveParent) {
  Harness h;
  h.host.Script("B", {R});
  auto tree_or = Tree::FromText(R"(
    <root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree">
        <ReactiveSequence><SubTree ID="Sub"/><Act name="B"/></ReactiveSequence>
      </BehaviorTree>
      <BehaviorTree ID="Sub"><Act name="A"/></BehaviorTree>
    </root>)", h.factory);
  ASSERT_TRUE(tree_or.ok()) << tree_or.status();
  auto tree = *(*tree_or)->Instantiate({.host = &h.host});
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(h.host.counters("A").starts, 2);
}

}  // namespace
}  // namespace btrl::bt
