// Specs of the root blackboard and of BT.CPP v4 SubTree port remapping.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::MainTree;

// Copies `in` to `out` and logs what it read ("<name>=<value>", or "<name>=unset").
struct CopyHost : Host {
  std::vector<std::string> log;
};

class Copy : public SyncActionNode {
 public:
  Copy(const NodeInit& init, CopyHost& host)
      : name_(init.name()), host_(host), in_(init.Input<double>("in")),
        out_(init.Output<double>("out")) {}
  static PortList ProvidedPorts() {
    return {InputPort<double>("in", "value to copy"), OutputPort<double>("out", "the copy")};
  }

 protected:
  NodeStatus Run() override {
    const double* v = in_.TryGet();
    host_.log.push_back(name_ + "=" + (v ? FormatPortValue(PortValue(*v)) : "unset"));
    if (v != nullptr) out_.Set(*v);
    return NodeStatus::kSuccess;
  }

 private:
  std::string name_;
  CopyHost& host_;
  Input<double> in_;
  Output<double> out_;
};

class BlackboardTest : public ::testing::Test {
 protected:
  BlackboardTest() { BTRL_CHECK((factory_.Register<Copy, CopyHost>("Copy").ok())); }

  StatusOr<std::unique_ptr<TreeInstance>> Make(std::string_view xml) {
    BTRL_ASSIGN_OR_RETURN(auto tree, Tree::FromText(xml, factory_, "bb.xml"));
    return tree->Instantiate({.host = &host_});
  }

  Factory factory_;
  CopyHost host_;
};

TEST_F(BlackboardTest, TreeEntriesExistUnsetWithTheirPortType) {
  auto tree = Make(MainTree(R"(<Copy in="{a}" out="{b}"/>)"));
  ASSERT_TRUE(tree.ok()) << tree.status();
  Blackboard& bb = (*tree)->blackboard();
  EXPECT_THAT(bb.Keys(), ElementsAre("a", "b"));
  EXPECT_TRUE(bb.Contains("a"));
  EXPECT_FALSE(bb.IsSet("a"));
  EXPECT_EQ(bb.EntryType("b"), PortType::kDouble);
  EXPECT_EQ(bb.Get<double>("a").status().code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(bb.Get<double>("zzz").status().code(), StatusCode::kNotFound);
  EXPECT_EQ(bb.TryGet<double>("a"), nullptr);
}

TEST_F(BlackboardTest, SetRequiresTheEntryTypeAndNewKeysGetTheirOwnEntry) {
  auto tree = Make(MainTree(R"(<Copy in="{a}" out="{b}"/>)"));
  ASSERT_TRUE(tree.ok());
  Blackboard& bb = (*tree)->blackboard();
  const Status wrong = bb.Set<int>("a", 1);
  EXPECT_EQ(wrong.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(wrong.message(), HasSubstr("'a' has type double, not int"));
  EXPECT_FALSE(bb.IsSet("a"));
  ASSERT_TRUE(bb.Set<double>("a", 1.5).ok());
  ASSERT_TRUE(bb.Set<std::string>("note", "mine").ok());
  EXPECT_EQ(*bb.Get<std::string>("note"), "mine");
  EXPECT_EQ(bb.Get<double>("note").status().code(), StatusCode::kInvalidArgument);
  ASSERT_TRUE(bb.SetFromString("a", "2.5").ok());
  EXPECT_FALSE(bb.SetFromString("a", "x").ok());
  EXPECT_EQ((*tree)->Tick(), NodeStatus::kSuccess);
  EXPECT_EQ(*bb.TryGet<double>("b"), 2.5);
  bb.UnsetAll();
  EXPECT_FALSE(bb.IsSet("b"));
}

TEST_F(BlackboardTest, InstancesHaveIndependentBlackboards) {
  auto tree = Tree::FromText(MainTree(R"(<Copy in="{a}" out="{b}"/>)"), factory_);
  ASSERT_TRUE(tree.ok());
  auto one = *(*tree)->Instantiate({.host = &host_});
  auto two = *(*tree)->Instantiate({.host = &host_});
  ASSERT_TRUE(one->blackboard().Set<double>("a", 1.0).ok());
  EXPECT_FALSE(two->blackboard().IsSet("a"));
}

constexpr char kIsolated[] = R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Sub"/>
      <Copy name="main" in="{x}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Sub"><Copy name="sub" in="{x}" out="{x}"/></BehaviorTree>
</root>)";

TEST_F(BlackboardTest, SubTreeBlackboardIsIsolatedByDefault) {
  auto tree = Make(kIsolated);
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_TRUE((*tree)->blackboard().Set<double>("x", 1.0).ok());
  EXPECT_EQ((*tree)->Tick(), NodeStatus::kSuccess);
  EXPECT_THAT(host_.log, ElementsAre("sub=unset", "main=1"));
}

TEST_F(BlackboardTest, SubTreePortsRemapToParentEntriesAndLiterals) {
  auto tree = Make(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Sub" src="{a}" dst="{result}" k="0.75"/>
      <SubTree ID="Same" out="{=}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Sub">
    <Sequence>
      <Copy name="copy" in="{src}" out="{dst}"/>
      <Copy name="literal" in="{k}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Same"><Copy name="same" in="{k}" out="{out}"/></BehaviorTree>
</root>)");
  ASSERT_TRUE(tree.ok()) << tree.status();
  Blackboard& bb = (*tree)->blackboard();
  EXPECT_THAT(bb.Keys(), ElementsAre("a", "out", "result"));
  ASSERT_TRUE(bb.Set<double>("a", 4.0).ok());
  EXPECT_EQ((*tree)->Tick(), NodeStatus::kSuccess);
  EXPECT_THAT(host_.log, ElementsAre("copy=4", "literal=0.75", "same=unset"));
  EXPECT_EQ(*bb.Get<double>("result"), 4.0);
  EXPECT_FALSE(bb.IsSet("out"));
}

TEST_F(BlackboardTest, AutoremapSharesSameNamedEntriesExceptPrivateOnes) {
  auto tree = Make(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Sub" _autoremap="true"/>
      <Copy name="after" in="{y}" out="{_p}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Sub">
    <Sequence><Copy name="sub" in="{x}" out="{y}"/><Copy name="private" in="{_p}"/></Sequence>
  </BehaviorTree>
</root>)");
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_TRUE((*tree)->blackboard().Set<double>("x", 3.0).ok());
  ASSERT_TRUE((*tree)->blackboard().Set<double>("_p", 9.0).ok());
  EXPECT_EQ((*tree)->Tick(), NodeStatus::kSuccess);
  EXPECT_THAT(host_.log, ElementsAre("sub=3", "private=unset", "after=3"));
}

TEST_F(BlackboardTest, AtKeyReachesTheRootBlackboardFromNestedSubTrees) {
  auto tree = Make(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree"><SubTree ID="A"/></BehaviorTree>
  <BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>
  <BehaviorTree ID="B"><Copy name="deep" in="{@goal}" out="{@seen}"/></BehaviorTree>
</root>)");
  ASSERT_TRUE(tree.ok()) << tree.status();
  ASSERT_TRUE((*tree)->blackboard().Set<double>("goal", 0.5).ok());
  EXPECT_EQ((*tree)->Tick(), NodeStatus::kSuccess);
  EXPECT_EQ(*(*tree)->blackboard().Get<double>("seen"), 0.5);
}

TEST_F(BlackboardTest, SubTreeLiteralThatDoesNotConvertIsALoadErrorAtTheSubTree) {
  auto tree = Make(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <SubTree ID="Sub" k="fast"/>
  </BehaviorTree>
  <BehaviorTree ID="Sub"><Copy in="{k}"/></BehaviorTree>
</root>)");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(),
              HasSubstr("bb.xml:3: SubTree port 'k' is used as double by port 'in' of Copy (line "
                        "5): expected a number (double), got \"fast\""));
}

TEST_F(BlackboardTest, RemappingChainsCarryTypeConflictsAcrossSubTrees) {
  auto tree = Make(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <Repeat num_cycles="{v}"><AlwaysSuccess/></Repeat>
      <SubTree ID="Sub" in="{v}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Sub"><Copy in="{in}"/></BehaviorTree>
</root>)");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(),
              HasSubstr("bb.xml:8: port 'in' of Copy has type double, but blackboard entry 'v' "
                        "already has type int"));
}

}  // namespace
}  // namespace btrl::bt
