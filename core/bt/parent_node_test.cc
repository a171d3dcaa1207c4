// Specs of user-registered ControlNode and DecoratorNode types (BT.CPP's registerNodeType for
// ControlNode / DecoratorNode subclasses): ticking and halting children, ports, child counts,
// generic tags, the TreeNodesModel, and the errors a faulty node type gets.
#include "core/bt/parent_node.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/factory.h"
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

// Ticks one child per tick, in turn; succeeds when the last child succeeded, fails on a failure.
class Alternate : public ControlNode {
 public:
  explicit Alternate(const NodeInit&) {}
  static int halts;

 protected:
  NodeStatus Tick() override {
    const NodeStatus s = TickChild(next_);
    if (s == R) return R;
    if (s == F) {
      next_ = 0;
      HaltChildren();
      return F;
    }
    if (++next_ < child_count()) return R;
    next_ = 0;
    HaltChildren();
    return S;
  }
  void OnHalted() override {
    ++halts;
    next_ = 0;
  }

 private:
  int next_ = 0;
};
int Alternate::halts = 0;

// Succeeds once its child has succeeded `times` times (resetting it in between), BT.CPP's
// custom-decorator tutorial shape; reports its count to an output port.
class SucceedAfter : public DecoratorNode {
 public:
  explicit SucceedAfter(const NodeInit& init)
      : times_(init.Input<int>("times")), done_(init.Output<int>("done")) {}
  static PortList ProvidedPorts() {
    return {InputPort<int>("times", 2, "successes needed"), OutputPort<int>("done", "count")};
  }

 protected:
  NodeStatus Tick() override {
    if (status() == NodeStatus::kIdle) count_ = 0;
    const NodeStatus s = TickChild();
    if (s != S) return s;
    HaltChild();
    done_.Set(++count_);
    return count_ >= times_.Get() ? S : R;
  }

 private:
  Input<int> times_;
  Output<int> done_;
  int count_ = 0;
};

// Faulty types: returns IDLE; ticks a child that does not exist.
class ReturnsIdle : public DecoratorNode {
 public:
  explicit ReturnsIdle(const NodeInit&) {}

 protected:
  NodeStatus Tick() override {
    TickChild();
    return NodeStatus::kIdle;
  }
};

class TicksChildFive : public ControlNode {
 public:
  explicit TicksChildFive(const NodeInit&) {}

 protected:
  NodeStatus Tick() override { return TickChild(5); }
};

// Sees the host, as leaves do.
class HostedControl : public ControlNode {
 public:
  HostedControl(const NodeInit&, testing::ScriptHost& host) : host_(host) {}

 protected:
  NodeStatus Tick() override {
    host_.log().push_back("hosted");
    return TickChild(0);
  }

 private:
  testing::ScriptHost& host_;
};

class UserParentTest : public ::testing::Test {
 protected:
  void SetUp() override {
    Alternate::halts = 0;
    ASSERT_TRUE(h.factory.Register<Alternate>("Alternate").ok());
    ASSERT_TRUE(h.factory.Register<SucceedAfter>("SucceedAfter").ok());
    ASSERT_TRUE(h.factory.Register<ReturnsIdle>("ReturnsIdle").ok());
    ASSERT_TRUE(h.factory.Register<TicksChildFive>("TicksChildFive").ok());
    ASSERT_TRUE((h.factory.Register<HostedControl, testing::ScriptHost>("HostedControl").ok()));
  }
  Harness h;
};

TEST_F(UserParentTest, FactoryRecordsTheKindAndTheModelTag) {
  EXPECT_EQ(h.factory.Find("Alternate")->kind, LeafKind::kControl);
  EXPECT_EQ(h.factory.Find("SucceedAfter")->kind, LeafKind::kDecorator);
  const std::string model = h.factory.TreeNodesModelXml();
  EXPECT_THAT(model, HasSubstr("<Control ID=\"Alternate\"/>"));
  EXPECT_THAT(model, HasSubstr("<Decorator ID=\"SucceedAfter\">"));
  EXPECT_THAT(model, HasSubstr("<input_port name=\"times\" type=\"int\" default=\"2\">"));
}

TEST_F(UserParentTest, AControlTicksItsChildrenAsItsTickSays) {
  auto tree = h.Make(R"(<Alternate><Sync name="A"/><Sync name="B"/><Sync name="C"/></Alternate>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run", "B:run", "C:run"));
  h.host.Script("B", {F});
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run", "B:run"));
}

TEST_F(UserParentTest, GenericTagsWorkAndMustMatchTheKind) {
  auto tree = h.Make(R"(<Control ID="Alternate"><Decorator ID="SucceedAfter" times="1">
                          <Sync name="A"/></Decorator></Control>)");
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  auto bad = Tree::FromText(testing::MainTree(R"(<Decorator ID="Alternate"><Sync/></Decorator>)"),
                            h.factory, "g.xml");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.status().message(), HasSubstr("g.xml:3: <Decorator ID=\"Alternate\">"));
  EXPECT_THAT(bad.status().message(), HasSubstr("Alternate is a Control node"));
}

TEST_F(UserParentTest, ADecoratorReadsAndWritesPorts) {
  auto tree = h.Make(R"(<Sequence>
                          <SucceedAfter times="3" done="{n}"><Sync name="A"/></SucceedAfter>
                          <ScriptCondition code="n == 3"/>
                        </Sequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(*tree->blackboard().TryGet<int>("n"), 1);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), S) << tree->error();
  EXPECT_EQ(h.host.counters("A").calls, 3);
}

TEST_F(UserParentTest, HaltingARunningControlCallsOnHaltedAndHaltsItsRunningChild) {
  h.host.Script("Guard", {S, F});
  h.host.Script("Act", {R});
  auto tree = h.Make(R"(<ReactiveSequence>
                          <Cond name="Guard"/>
                          <Alternate><Act name="Act"/><Sync name="B"/></Alternate>
                        </ReactiveSequence>)");
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_EQ(Alternate::halts, 1);
  EXPECT_EQ(h.host.counters("Act").halts, 1);
  EXPECT_EQ(h.host.counters("B").calls, 0);
}

TEST_F(UserParentTest, TreeHaltReachesChildrenOfAUserDecorator) {
  h.host.Script("Act", {R});
  auto tree = h.Make(R"(<SucceedAfter><Act name="Act"/></SucceedAfter>)");
  EXPECT_EQ(tree->Tick(), R);
  tree->Halt();
  EXPECT_EQ(h.host.counters("Act").halts, 1);
}

TEST_F(UserParentTest, ChildCountsAreCheckedAtLoad) {
  auto two = Tree::FromText(testing::MainTree(R"(<SucceedAfter><Sync/><Sync/></SucceedAfter>)"),
                            h.factory, "c.xml");
  ASSERT_FALSE(two.ok());
  EXPECT_THAT(two.status().message(),
              HasSubstr("c.xml:3: decorator SucceedAfter must have exactly one child, has 2"));
  auto none = Tree::FromText(testing::MainTree(R"(<Alternate/>)"), h.factory, "c.xml");
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.status().message(),
              HasSubstr("control node Alternate must have at least one child"));
}

TEST_F(UserParentTest, LearnIsRefusedOnAUserDecoratorsPorts) {
  auto t = Tree::FromText(testing::MainTree(R"x(<SucceedAfter times="learn(1, 3)"><Sync/></SucceedAfter>)x"),
                          h.factory, "l.xml");
  ASSERT_FALSE(t.ok());
  EXPECT_THAT(t.status().message(), HasSubstr("learn() on port 'times' of SucceedAfter"));
}

TEST_F(UserParentTest, ReturningIdleIsAnErrorAndFails) {
  auto tree = h.Make(R"(<ReturnsIdle><Sync name="A"/></ReturnsIdle>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(),
              HasSubstr("Tick() returned IDLE, which a DecoratorNode may not return"));
}

TEST_F(UserParentTest, TickingAChildThatDoesNotExistIsAnError) {
  auto tree = h.Make(R"(<TicksChildFive><Sync name="A"/></TicksChildFive>)");
  EXPECT_EQ(tree->Tick(), F);
  EXPECT_THAT(tree->error().message(), HasSubstr("TickChild(5) but it has 1 children"));
}

TEST_F(UserParentTest, AHostedControlGetsTheInstancesHost) {
  auto tree = h.Make(R"(<HostedControl><Sync name="A"/></HostedControl>)");
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(h.host.log(), ElementsAre("hosted", "A:run"));
}

TEST_F(UserParentTest, ChildrenMayBeSubTreesAndLearnableActions) {
  auto tree = Tree::FromText(R"x(<root BTCPP_format="4" main_tree_to_execute="MainTree">
      <BehaviorTree ID="MainTree">
        <Alternate><SubTree ID="Sub"/><Move name="M" dx="learn(-1, 1)" dz="0"/></Alternate>
      </BehaviorTree>
      <BehaviorTree ID="Sub"><Sync name="A"/></BehaviorTree></root>)x",
                             h.factory, "s.xml");
  ASSERT_TRUE(tree.ok()) << tree.status();
  EXPECT_EQ((*tree)->parameter_space().total_components(), 1);
}

TEST(UserParentRegistrationTest, BuiltInNamesAreRefused) {
  Factory f;
  const Status s = f.Register<Alternate>("Sequence");
  EXPECT_FALSE(s.ok());
  EXPECT_THAT(s.message(), HasSubstr("is a built-in node"));
}

}  // namespace
}  // namespace btrl::bt
