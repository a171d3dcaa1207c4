// Specs of BT.CPP v4's scripted pre- and post-conditions, on leaves, controls and SubTrees:
// _failureIf, _successIf, _skipIf, _while (checked when the node is idle; _while also while it
// runs) and _onSuccess, _onFailure, _onHalted, _post.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;
using testing::F;
using testing::Harness;
using testing::R;
using testing::S;
constexpr NodeStatus K = NodeStatus::kSkipped;

TEST(PreConditionTest, FailureIfAndSuccessIfReplaceTheTick) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="x := 1"/>
      <Sync name="A" _successIf="x == 1"/>
      <Sync name="B" _failureIf="x == 1"/>
      <Sync name="C"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), IsEmpty()) << "neither A nor B ran";
}

TEST(PreConditionTest, FalseConditionsLetTheNodeRun) {
  Harness h;
  auto tree = h.Make(R"(<Sync name="A" _successIf="false" _failureIf="false" _skipIf="false"/>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run"));
}

TEST(PreConditionTest, FailureIfIsCheckedBeforeSuccessIf) {
  Harness h;
  auto tree = h.Make(R"(<Sync name="A" _successIf="true" _failureIf="true"/>)");
  EXPECT_EQ(tree->Tick(), F);
}

TEST(PreConditionTest, SkipIfSkipsTheNodeAndItsParentGoesOn) {
  Harness h;
  auto tree = h.Make(R"(<Sequence><Sync name="A" _skipIf="true"/><Sync name="B"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("B:run"));
}

TEST(PreConditionTest, WhileFalseSkipsAnIdleNodeAndHaltsARunningOne) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(R"(
    <ReactiveSequence>
      <Sync name="Tick"/>
      <Act name="A" _while="go"/>
    </ReactiveSequence>)");
  ASSERT_TRUE(tree->blackboard().Set<bool>("go", true).ok());
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  ASSERT_TRUE(tree->blackboard().Set<bool>("go", false).ok());
  EXPECT_EQ(tree->Tick(), S) << "A halted and skipped; the sequence succeeds";
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("Tick:run", "A:start", "Tick:run", "A:running",
                                            "Tick:run", "A:halt"));
}

TEST(PreConditionTest, ConditionsOnAControlNode) {
  Harness h;
  auto tree = h.Make(R"(
    <Fallback>
      <Sequence _skipIf="skip"><Sync name="A"/></Sequence>
      <Sync name="B"/>
    </Fallback>)");
  ASSERT_TRUE(tree->blackboard().Set<bool>("skip", true).ok());
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("B:run"));
}

TEST(PreConditionTest, AllSkippedRootIsSkipped) {
  Harness h;
  auto tree = h.Make(R"(<Sync name="A" _skipIf="true"/>)");
  EXPECT_EQ(tree->Tick(), K);
  EXPECT_EQ(tree->Tick(), K);
}

TEST(PreConditionTest, AScriptErrorFailsTheNode) {
  Harness h;
  auto tree = h.Make(R"(<Sync name="A" _skipIf="undefined_key"/>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), ::testing::HasSubstr("'undefined_key' is not set"));
}

TEST(PostConditionTest, OnSuccessOnFailureAndPostRunAfterTheNodeFinishes) {
  Harness h;
  h.host.Script("B", {F});
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="log := ''"/>
      <Sync name="A" _onSuccess="log = log .. 'A+'" _onFailure="log = log .. 'A-'" _post="log = log .. 'a'"/>
      <ForceSuccess>
        <Sync name="B" _onSuccess="log = log .. 'B+'" _onFailure="log = log .. 'B-'" _post="log = log .. 'b'"/>
      </ForceSuccess>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(*tree->blackboard().TryGet<std::string>("log"), "A+aB-b");
}

TEST(PostConditionTest, PostDoesNotRunWhileTheNodeIsRunning) {
  Harness h;
  h.host.Script("A", {R, S});
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="n := 0"/>
      <Act name="A" _post="n += 1"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(*tree->blackboard().TryGet<double>("n"), 0.0);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(*tree->blackboard().TryGet<double>("n"), 1.0);
}

TEST(PostConditionTest, OnHaltedRunsWhenARunningNodeIsHalted) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="halted := false"/>
      <Act name="A" _onHalted="halted = true"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_FALSE(*tree->blackboard().TryGet<bool>("halted"));
  tree->Halt();
  EXPECT_TRUE(*tree->blackboard().TryGet<bool>("halted"));
}

TEST(PostConditionTest, APreConditionResultAlsoRunsThePostConditions) {
  Harness h;
  auto tree = h.Make(R"(
    <Sequence>
      <Script code="n := 0"/>
      <Sync name="A" _successIf="true" _onSuccess="n = 7"/>
    </Sequence>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(*tree->blackboard().TryGet<double>("n"), 7.0);
  EXPECT_EQ(h.host.counters("A").calls, 0);
}

TEST(ConditionsOnSubTreeTest, TheSubTreeNodeItselfIsConditioned) {
  Harness h;
  auto tree = Tree::FromText(R"(
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Script code="door_open := false"/>
      <SubTree ID="Pass" _skipIf="!door_open"/>
      <Sync name="After"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Pass"><Sync name="Through"/></BehaviorTree>
</root>)", h.factory);
  ASSERT_TRUE(tree.ok()) << tree.status();
  auto inst = (*tree)->Instantiate({.host = &h.host});
  ASSERT_TRUE(inst.ok());
  EXPECT_EQ((*inst)->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("After:run"));
}

}  // namespace
}  // namespace btrl::bt
