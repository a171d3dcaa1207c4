// Tick-by-tick specs of the control nodes, against BehaviorTree.CPP v4 semantics.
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

TEST(SequenceTest, TicksNextChildInTheSameTickAfterASuccess) {
  Harness h;
  h.host.Script("B", {R});
  auto tree = h.Make(R"(<Sequence><Act name="A"/><Act name="B"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "B:start"));
}

TEST(SequenceTest, ResumesTheRunningChildWithoutReTickingEarlierOnes) {
  Harness h;
  h.host.Script("A", {R, R, S});
  auto tree = h.Make(R"(<Sequence><Cond name="C"/><Act name="A"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start"));
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:running"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:running"));
  EXPECT_EQ(tree->status(), S);
}

TEST(SequenceTest, FailureStopsAndTheNextTickStartsOverFromTheFirstChild) {
  Harness h;
  h.host.Script("C", {F, S});
  auto tree = h.Make(
      R"(<Sequence><Act name="A"/><Cond name="C"/><Act name="B"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "C:check"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "C:check", "B:start"));
}

TEST(SequenceTest, StartsOverAfterSucceeding) {
  Harness h;
  auto tree = h.Make(R"(<Sequence><Act name="A"/><Act name="B"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(h.host.counters("A").starts, 2);
  EXPECT_EQ(h.host.counters("B").starts, 2);
}

TEST(SequenceWithMemoryTest, FailureKeepsItsPlaceSoTheFailedChildIsRetried) {
  Harness h;
  h.host.Script("A", {R, S});
  h.host.Script("B", {F, S});
  auto tree = h.Make(
      R"(<SequenceWithMemory><Act name="A"/><Act name="B"/></SequenceWithMemory>)");
  EXPECT_EQ(tree->Tick(), R);  // A starts
  EXPECT_EQ(tree->Tick(), F);  // A succeeds, B starts and fails
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:running", "B:start"));
  EXPECT_EQ(tree->Tick(), S);  // B is retried; A is not restarted
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("B:start"));
}

TEST(SequenceWithMemoryTest, YieldsAfterAChildThatSucceededWithinOneTick) {
  // BT.CPP v4: an instantaneous success returns RUNNING so the next child starts on the next tick.
  Harness h;
  auto tree = h.Make(
      R"(<SequenceWithMemory><Cond name="C"/><Act name="A"/></SequenceWithMemory>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start"));
}

TEST(SequenceWithMemoryTest, HaltThenTickResumesAtTheSameChild) {
  Harness h;
  h.host.Script("B", {R});
  auto tree = h.Make(
      R"(<SequenceWithMemory><Act name="A"/><Act name="B"/></SequenceWithMemory>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);  // B running
  tree->Halt();
  EXPECT_EQ(h.host.counters("B").halts, 1);
  h.host.TakeLog();
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("B:start"));
}

TEST(ReactiveSequenceTest, ReChecksEarlierChildrenEveryTick) {
  Harness h;
  h.host.Script("A", {R, R, S});
  auto tree = h.Make(R"(<ReactiveSequence><Cond name="C"/><Act name="A"/></ReactiveSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start"));
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:running"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:running"));
}

TEST(ReactiveSequenceTest, HaltsRunningChildWhenEarlierConditionFails) {
  Harness h;
  h.host.Script("C", {S, F});
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<ReactiveSequence><Cond name="C"/><Act name="A"/></ReactiveSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  h.host.TakeLog();
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:halt"));
  EXPECT_EQ(h.host.counters("A").halts, 1);
}

TEST(ReactiveSequenceTest, HaltReachesTheRunningLeafThroughNestedNodes) {
  Harness h;
  h.host.Script("C", {S, F});
  h.host.Script("A", {R});
  auto tree = h.Make(R"(
    <ReactiveSequence>
      <Cond name="C"/>
      <Sequence><Sync name="X"/><ForceSuccess><Act name="A"/></ForceSuccess></Sequence>
    </ReactiveSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "X:run", "A:start"));
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:halt"));
}

TEST(ReactiveSequenceTest, InnerSequenceKeepsItsPlaceWhileConditionsHold) {
  Harness h;
  h.host.Script("B", {R});
  auto tree = h.Make(R"(
    <ReactiveSequence>
      <Cond name="C"/>
      <Sequence><Act name="A"/><Act name="B"/></Sequence>
    </ReactiveSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start", "B:start"));
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "B:running"));
}

TEST(ReactiveSequenceTest, RestartsAFinishedActionSiblingOfTheRunningChild) {
  // BT.CPP: siblings of the running child are reset, so a finished action starts again.
  Harness h;
  h.host.Script("B", {R});
  auto tree = h.Make(R"(<ReactiveSequence><Act name="A"/><Act name="B"/></ReactiveSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "B:start", "A:start", "B:running"));
}

TEST(FallbackTest, TriesTheNextChildInTheSameTickAfterAFailure) {
  Harness h;
  h.host.Script("C", {F});
  h.host.Script("A", {R, S});
  auto tree = h.Make(R"(<Fallback><Cond name="C"/><Act name="A"/></Fallback>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start"));
  EXPECT_EQ(tree->Tick(), S);  // not reactive: C is not re-checked
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:running"));
}

TEST(FallbackTest, SucceedsAtTheFirstSuccessWithoutTickingTheRest) {
  Harness h;
  h.host.Script("C", {F});
  auto tree = h.Make(R"(<Fallback><Cond name="C"/><Act name="A"/><Act name="B"/></Fallback>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start"));
}

TEST(FallbackTest, FailsWhenEveryChildFailsAndStartsOver) {
  Harness h;
  h.host.Script("C", {F});
  h.host.Script("A", {F});
  auto tree = h.Make(R"(<Fallback><Cond name="C"/><Act name="A"/></Fallback>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start", "C:check", "A:start"));
}

TEST(ReactiveFallbackTest, HaltsRunningChildWhenEarlierChildSucceeds) {
  Harness h;
  h.host.Script("C", {F, S});
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<ReactiveFallback><Cond name="C"/><Act name="A"/></ReactiveFallback>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:start"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "A:halt"));
}

TEST(ReactiveFallbackTest, ReChecksEarlierChildrenWhileOneRuns) {
  Harness h;
  h.host.Script("C", {F});
  h.host.Script("A", {R, R, F});
  auto tree = h.Make(R"(<ReactiveFallback><Cond name="C"/><Act name="A"/></ReactiveFallback>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(h.host.counters("C").calls, 3);
  EXPECT_EQ(h.host.counters("A").runnings, 2);
}

TEST(ParallelTest, SucceedsOnceSuccessCountChildrenSucceededAndHaltsTheRest) {
  Harness h;
  h.host.Script("B", {R});
  auto tree = h.Make(R"(
    <Parallel success_count="2">
      <Act name="A"/><Act name="B"/><Act name="C"/>
    </Parallel>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "B:start", "C:start", "B:halt"));
}

TEST(ParallelTest, DefaultNeedsAllChildrenAndDoesNotReTickFinishedOnes) {
  Harness h;
  h.host.Script("B", {R, R, S});
  auto tree = h.Make(R"(<Parallel><Act name="A"/><Act name="B"/></Parallel>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(),
              ElementsAre("A:start", "B:start", "B:running", "B:running"));
}

TEST(ParallelTest, FailsAtFailureCountAndHaltsRunningChildren) {
  Harness h;
  h.host.Script("A", {R});
  h.host.Script("B", {R, F});
  auto tree = h.Make(R"(<Parallel><Act name="A"/><Act name="B"/></Parallel>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(h.host.counters("A").halts, 1);
  EXPECT_EQ(h.host.counters("B").halts, 0);
}

TEST(ParallelTest, NegativeThresholdsCountFromTheNumberOfChildren) {
  // success_count -2 of 3 children: 3 - 2 + 1 = 2 successes; failure_count -1: all 3 must fail.
  Harness h;
  h.host.Script("A", {F});
  h.host.Script("B", {R, S});
  auto tree = h.Make(R"(
    <Parallel success_count="-2" failure_count="-1">
      <Act name="A"/><Act name="B"/><Act name="C"/>
    </Parallel>)");
  EXPECT_EQ(tree->Tick(), R);  // one failure, one success, B running
  EXPECT_EQ(tree->Tick(), S);  // B succeeds: 2 successes
}

TEST(ParallelTest, FailsAsSoonAsSuccessBecomesImpossible) {
  Harness h;
  h.host.Script("A", {F});
  h.host.Script("B", {R});
  auto tree = h.Make(R"(
    <Parallel success_count="3" failure_count="3">
      <Act name="A"/><Act name="B"/><Act name="C"/>
    </Parallel>)");
  EXPECT_EQ(tree->Tick(), F);  // after A fails, 3 successes out of 3 are out of reach
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start"));
}

TEST(ParallelTest, ReadsThresholdsFromTheBlackboard) {
  Harness h;
  h.host.Script("B", {R});
  auto tree = h.Make(R"(
    <Parallel success_count="{need}"><Act name="A"/><Act name="B"/></Parallel>)");
  ASSERT_TRUE(tree->blackboard().Set<int>("need", 1).ok());
  EXPECT_EQ(tree->Tick(), S);
  ASSERT_TRUE(tree->blackboard().Set<int>("need", 5).ok());
  EXPECT_EQ(tree->Tick(), F);  // more than the children: fails with an error
  EXPECT_THAT(tree->error().message(), ::testing::HasSubstr("success_count 5 exceeds"));
}

}  // namespace
}  // namespace btrl::bt
