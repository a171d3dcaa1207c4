// Specs of TreeInstance as a whole: tickOnce restarts, Halt, and how misbehaving leaves (bad
// statuses, exceptions) are contained.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <stdexcept>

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

TEST(TreeInstanceTest, StatusIsIdleUntilTheFirstTickAndAfterHalt) {
  Harness h;
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<Act name="A"/>)");
  EXPECT_EQ(tree->status(), NodeStatus::kIdle);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->status(), R);
  tree->Halt();
  EXPECT_EQ(tree->status(), NodeStatus::kIdle);
  EXPECT_EQ(h.host.counters("A").halts, 1);
  EXPECT_TRUE(tree->error().ok());
}

TEST(TreeInstanceTest, AStatefulRootStartsOverAfterFinishing) {
  Harness h;
  h.host.Script("A", {S, R, F});
  auto tree = h.Make(R"(<Act name="A"/>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:start", "A:start", "A:running"));
}

TEST(TreeInstanceTest, AConditionReturningRunningFailsWithAnError) {
  Harness h;
  h.host.Script("C", {R});
  auto tree = h.Make("<Fallback>\n<Cond name=\"C\"/>\n<AlwaysSuccess/>\n</Fallback>");
  EXPECT_EQ(tree->Tick(), S);  // the condition counts as failed; the Fallback goes on
  EXPECT_THAT(tree->error().message(),
              HasSubstr(":4: node Cond 'C' (MainTree/Fallback/C): Check() returned RUNNING"));
}

TEST(TreeInstanceTest, ASyncActionReturningRunningFails) {
  Harness h;
  h.host.Script("X", {R});
  auto tree = h.Make(R"(<Sync name="X"/>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("Run() returned RUNNING"));
}

TEST(TreeInstanceTest, AStatefulActionReturningIdleFails) {
  Harness h;
  h.host.Script("A", {NodeStatus::kIdle});
  auto tree = h.Make(R"(<Act name="A"/>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("OnStart() returned IDLE"));
}

// Throws from Check() when its input is negative.
class Grumpy : public ConditionNode {
 public:
  explicit Grumpy(const NodeInit& init) : mood_(init.Input<int>("mood")) {}
  static PortList ProvidedPorts() { return {InputPort<int>("mood", "negative: throw")}; }

 protected:
  NodeStatus Check() override {
    if (mood_.Get() < 0) throw std::runtime_error("bad mood");
    return NodeStatus::kSuccess;
  }

 private:
  Input<int> mood_;
};

TEST(TreeInstanceTest, AnExceptionFromALeafIsFatalAndHaltsTheTree) {
  Harness h;
  ASSERT_TRUE(h.factory.Register<Grumpy>("Grumpy").ok());
  h.host.Script("A", {R});
  auto tree = h.Make(R"(<ReactiveSequence><Grumpy mood="{m}"/><Act name="A"/></ReactiveSequence>)");
  ASSERT_TRUE(tree->blackboard().Set<int>("m", 1).ok());
  EXPECT_EQ(tree->Tick(), R);
  ASSERT_TRUE(tree->blackboard().Set<int>("m", -1).ok());
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(tree->error().code(), StatusCode::kInternal);
  EXPECT_THAT(tree->error().message(),
              HasSubstr("node Grumpy (MainTree/ReactiveSequence/Grumpy): threw during the tick: "
                        "bad mood"));
  EXPECT_EQ(h.host.counters("A").halts, 1);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(h.host.counters("A").runnings, 0);
}

TEST(TreeInstanceTest, TheFirstRuntimeErrorIsKept) {
  Harness h;
  h.host.Script("C", {R});
  h.host.Script("X", {R});
  auto tree = h.Make(R"(<Sequence><Inverter><Cond name="C"/></Inverter><Sync name="X"/></Sequence>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("Check() returned RUNNING"));
}

}  // namespace
}  // namespace btrl::bt
