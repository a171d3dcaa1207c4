// Tick-by-tick specs of the BehaviorTree.CPP v4 built-ins added for parity: Script and blackboard
// leaves, Sleep, the async controls, ParallelAll, IfThenElse, WhileDoElse, TryCatch, Switch, and the
// decorators RunOnce, Precondition, Loop*, SkipUnlessUpdated, WaitValueUpdate.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::F;
using testing::Harness;
using testing::R;
using testing::S;
constexpr NodeStatus K = NodeStatus::kSkipped;

TEST(SetBlackboardTest, WritesALiteralConvertedToTheEntrysType) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <SetBlackboard value="0.5" output_key="dx"/>
      <SetBlackboard value="{dx}" output_key="{dz}"/>
      <Move name="M" dx="{dx}" dz="{dz}"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_THAT(h.host.log(), ElementsAre("M:start dx=0.5 dz=0.5"));
}

TEST(SetBlackboardTest, ALiteralThatDoesNotConvertIsALoadError) {
  Harness h;
  auto tree = Tree::FromText(testing::MainTree(R"(
    <Sequence><SetBlackboard value="abc" output_key="dx"/><Move dx="{dx}" dz="0"/></Sequence>)"),
                             h.factory, "t.xml");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("SetBlackboard value \"abc\" for entry 'dx'"));
}

TEST(UnsetBlackboardTest, MakesTheEntryUnreadable) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="x := 1"/>
      <UnsetBlackboard key="x"/>
      <ScriptCondition code="x == 1"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("'x' is not set"));
}

TEST(SleepTest, RunsUntilMsecHaveElapsedOnTheInstanceClock) {
  Harness h;
  auto tree = h.Make(R"(<Sleep msec="100"/>)");
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(99'000);
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(1'000);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), R) << "starts over";
}

TEST(SleepTest, ZeroSucceedsAtOnce) {
  Harness h;
  EXPECT_EQ(h.Make(R"(<Sleep msec="0"/>)")->Tick(), S);
}

TEST(WasEntryUpdatedTest, SucceedsOnceAfterEachWrite) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="n := 1"/>
      <ReactiveSequence>
        <WasEntryUpdated entry="n"/>
      </ReactiveSequence>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S);  // written by the Script in this tick
  EXPECT_EQ(tree->Tick(), S);  // written again
  auto t2 = h.Make(R"(<WasEntryUpdated entry="{never}"/>)");
  EXPECT_EQ(t2->Tick(), F);
  ASSERT_TRUE(t2->blackboard().Set<std::string>("never", "x").ok());
  EXPECT_EQ(t2->Tick(), S);
  EXPECT_EQ(t2->Tick(), F) << "not written since";
}

TEST(AsyncSequenceTest, YieldsAfterEachChildThatSucceededWithinOneTick) {
  Harness h;
  auto tree = h.Make(R"(<AsyncSequence><Sync name="A"/><Sync name="B"/><Sync name="C"/></AsyncSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run"));
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("B:run"));
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:run"));
}

TEST(AsyncSequenceTest, FailureResetsToTheFirstChild) {
  Harness h;
  h.host.Script("B", {F, S});
  auto tree = h.Make(R"(<AsyncSequence><Sync name="A"/><Sync name="B"/></AsyncSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run", "B:run", "A:run"));
}

TEST(AsyncFallbackTest, YieldsAfterEachFailureAndSucceedsOnTheFirstSuccess) {
  Harness h;
  h.host.Script("A", {F});
  auto tree = h.Make(R"(<AsyncFallback><Sync name="A"/><Sync name="B"/></AsyncFallback>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run", "B:run"));
}

TEST(ParallelAllTest, WaitsForEveryChildThenFailsAtMaxFailures) {
  Harness h;
  h.host.Script("A", {R, S});
  h.host.Script("B", {F});
  auto tree = h.Make(R"(<ParallelAll max_failures="1"><Act name="A"/><Act name="B"/></ParallelAll>)");
  EXPECT_EQ(tree->Tick(), R) << "B failed, but A is still running";
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "B:start", "A:running"));
  auto t2 = h.Make(R"(<ParallelAll max_failures="2"><Act name="C"/><Act name="B"/></ParallelAll>)");
  EXPECT_EQ(t2->Tick(), S) << "one failure is below max_failures";
}

TEST(IfThenElseTest, RunsThenOrElseAndFailsWithoutElse) {
  Harness h;
  h.host.Script("C", {S, F, F});
  auto tree = h.Make(R"(<IfThenElse><Cond name="C"/><Sync name="T"/><Sync name="E"/></IfThenElse>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "T:run", "C:check", "E:run"));
  auto t2 = h.Make(R"(<IfThenElse><Cond name="C"/><Sync name="T"/></IfThenElse>)");
  EXPECT_EQ(t2->Tick(), F);
}

TEST(IfThenElseTest, DoesNotReEvaluateTheConditionWhileTheBranchRuns) {
  Harness h;
  h.host.Script("T", {R, R, S});
  auto tree = h.Make(R"(<IfThenElse><Cond name="C"/><Act name="T"/></IfThenElse>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(h.host.counters("C").calls, 1);
}

TEST(IfThenElseTest, NeedsTwoOrThreeChildren) {
  Harness h;
  auto tree = Tree::FromText(testing::MainTree("<IfThenElse><AlwaysSuccess/></IfThenElse>"),
                             h.factory);
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("IfThenElse must have 2 or 3 children, has 1"));
}

TEST(WhileDoElseTest, ReEvaluatesTheConditionAndHaltsTheOtherBranch) {
  Harness h;
  h.host.Script("C", {S, F});
  h.host.Script("D", {R});
  h.host.Script("E", {R});
  auto tree = h.Make(R"(<WhileDoElse><Cond name="C"/><Act name="D"/><Act name="E"/></WhileDoElse>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:check", "D:start", "C:check", "D:halt", "E:start"));
}

TEST(TryCatchTest, RunsTheCatchBlockAfterAFailureThenFails) {
  Harness h;
  h.host.Script("B", {F});
  h.host.Script("Catch", {R, S});
  auto tree = h.Make(
      R"(<TryCatch><Sync name="A"/><Sync name="B"/><Act name="Catch"/></TryCatch>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run", "B:run", "Catch:start", "Catch:running"));
  auto t2 = h.Make(R"(<TryCatch><Sync name="A"/><Sync name="Z"/></TryCatch>)");
  EXPECT_EQ(t2->Tick(), S) << "no failure: the catch block does not run";
  EXPECT_EQ(h.host.counters("Z").calls, 0);
}

TEST(TryCatchTest, CatchOnHaltRunsTheCatchBlockWhenHalted) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(
      R"(<TryCatch catch_on_halt="true"><Act name="A"/><Sync name="Catch"/></TryCatch>)");
  EXPECT_EQ(tree->Tick(), R);
  tree->Halt();
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:halt", "Catch:run"));
}

TEST(SwitchTest, TicksTheMatchingCaseOrTheDefault) {
  Harness h;
  auto tree = h.Make(R"(
    <Switch3 variable="{mode}" case_1="walk" case_2="1.5" case_3="run">
      <Sync name="Walk"/><Sync name="Num"/><Sync name="Run"/><Sync name="Default"/>
    </Switch3>)");
  EXPECT_EQ(tree->Tick(), S);  // unset: default
  ASSERT_TRUE(tree->blackboard().Set<std::string>("mode", "run").ok());
  EXPECT_EQ(tree->Tick(), S);
  ASSERT_TRUE(tree->blackboard().Set<std::string>("mode", "1.50").ok());
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("Default:run", "Run:run", "Num:run"));
}

TEST(SwitchTest, HaltsTheRunningCaseWhenTheVariableChanges) {
  Harness h;
  h.host.Script("A", {R});
  h.host.Script("B", {R});
  auto tree = h.Make(R"(
    <Switch2 variable="{v}" case_1="1" case_2="2"><Act name="A"/><Act name="B"/><Sync name="D"/></Switch2>)");
  ASSERT_TRUE(tree->blackboard().Set<std::string>("v", "1").ok());
  EXPECT_EQ(tree->Tick(), R);
  ASSERT_TRUE(tree->blackboard().Set<std::string>("v", "2").ok());
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:halt", "B:start"));
}

TEST(RunOnceTest, RunsItsChildOnceThenSkips) {
  Harness h;
  auto tree = h.Make(R"(<Sequence><RunOnce><Sync name="Init"/></RunOnce><Sync name="Work"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("Init:run", "Work:run", "Work:run"));
  auto t2 = h.Make(R"(<RunOnce then_skip="false"><Sync name="X"/></RunOnce>)");
  h.host.Script("X", {F});
  EXPECT_EQ(t2->Tick(), F);
  EXPECT_EQ(t2->Tick(), F) << "the remembered result";
  EXPECT_EQ(h.host.counters("X").calls, 1);
}

TEST(RunOnceTest, AloneItIsSkipped) {
  Harness h;
  auto tree = h.Make(R"(<RunOnce><Sync name="X"/></RunOnce>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), K);
}

TEST(PreconditionTest, TicksTheChildOnlyWhenTheScriptIsTrue) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="ready := false"/>
      <Precondition if="ready" else="SUCCESS"><Sync name="X"/></Precondition>
      <Script code="ready = true"/>
      <Precondition if="ready"><Sync name="Y"/></Precondition>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("Y:run"));
}

TEST(PreconditionTest, ARunningChildIsNotReChecked) {
  Harness h;
  h.host.Script("A", {R, S});
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="go := true"/>
      <Precondition if="go"><Act name="A"/></Precondition>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  tree->blackboard().Set<bool>("go", false).ok();
  EXPECT_EQ(tree->Tick(), S);
}

TEST(LoopTest, PopsEachLiteralItemIntoValueThenReturnsIfEmpty) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="sum := 0"/>
      <LoopDouble queue="1.5;2;3" value="{x}">
        <Script code="sum += x"/>
      </LoopDouble>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S) << "the queue is empty: if_empty";
  EXPECT_EQ(*tree->blackboard().TryGet<double>("sum"), 6.5);
}

TEST(LoopTest, ConsumesABlackboardQueueAndFailsWhenTheChildFails) {
  Harness h;
  auto tree = h.Make(R"(
    <LoopInt queue="{items}" value="{n}" if_empty="FAILURE">
      <ScriptCondition code="n &lt; 3"/>
    </LoopInt>)");
  ASSERT_TRUE(tree->blackboard().Set<std::string>("items", "1;2;5").ok());
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F) << "5 >= 3";
  EXPECT_EQ(tree->Tick(), F) << "empty: if_empty=FAILURE";
  EXPECT_EQ(*tree->blackboard().TryGet<int>("n"), 5);
}

TEST(LoopTest, LoopStringAndLoopBoolTypeTheirValue) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="s := ''"/>
      <LoopString queue="a;b" value="{w}"><Script code="s = s .. w"/></LoopString>
      <LoopBool queue="true;false" value="{b}"><AlwaysSuccess/></LoopBool>
    </Sequence>)");
  NodeStatus st = R;
  for (int k = 0; k < 10 && st == R; ++k) st = tree->Tick();
  EXPECT_EQ(st, S);
  EXPECT_EQ(*tree->blackboard().TryGet<std::string>("s"), "ab");
  EXPECT_EQ(*tree->blackboard().TryGet<bool>("b"), false);
}

TEST(SkipUnlessUpdatedTest, SkipsUntilTheEntryIsWritten) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <SkipUnlessUpdated entry="goal"><Sync name="Plan"/></SkipUnlessUpdated>
      <Sync name="Go"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
  ASSERT_TRUE(tree->blackboard().Set<std::string>("goal", "A").ok());
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("Go:run", "Plan:run", "Go:run", "Go:run"));
}

TEST(WaitValueUpdateTest, RunsUntilTheEntryIsWritten) {
  Harness h;
  auto tree = h.Make(R"(<WaitValueUpdate entry="{goal}"><Sync name="Plan"/></WaitValueUpdate>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  ASSERT_TRUE(tree->blackboard().Set<std::string>("goal", "A").ok());
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), R);
}

TEST(SkippedTest, ASequenceOfSkippedChildrenIsSkippedAndAParentPassesOverIt) {
  Harness h;
  auto tree = h.Make(R"(
    <Fallback>
      <Sequence><Sync name="A" _skipIf="true"/><Sync name="B" _skipIf="true"/></Sequence>
      <Sync name="C"/>
    </Fallback>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("C:run"));
}

TEST(SkippedTest, InverterPassesSkippedThrough) {
  Harness h;
  auto tree = h.Make(R"(<Inverter><Sync name="A" _skipIf="true"/></Inverter>)");
  EXPECT_EQ(tree->Tick(), K);
}

}  // namespace
}  // namespace btrl::bt
