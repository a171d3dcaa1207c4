// Specs of node registration, the Groot model export, and a Tree outliving its Factory.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/factory.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::HasSubstr;
using testing::MainTree;

class Ping : public ConditionNode {
 public:
  explicit Ping(const NodeInit&) {}

 protected:
  NodeStatus Check() override { return NodeStatus::kSuccess; }
};

class BadPorts : public SyncActionNode {
 public:
  explicit BadPorts(const NodeInit&) {}
  static PortList ProvidedPorts() { return {InputPort<int>("n"), InputPort<double>("n")}; }

 protected:
  NodeStatus Run() override { return NodeStatus::kSuccess; }
};

TEST(FactoryTest, DerivesTheKindFromTheBaseClass) {
  Factory f;
  ASSERT_TRUE(f.Register<Ping>("Ping").ok());
  ASSERT_TRUE(testing::RegisterFakes(f).ok());
  EXPECT_EQ(f.Find("Ping")->kind, LeafKind::kCondition);
  EXPECT_EQ(f.Find("Sync")->kind, LeafKind::kSyncAction);
  EXPECT_EQ(f.Find("Act")->kind, LeafKind::kStatefulAction);
  EXPECT_EQ(f.Find("Act")->host_type, "btrl::bt::testing::ScriptHost");
  EXPECT_EQ(f.Find("Ping")->host_type, "");
  EXPECT_EQ(f.Find("Nope"), nullptr);
}

TEST(FactoryTest, RejectsDuplicateBuiltInKeywordAndMalformedIds) {
  Factory f;
  ASSERT_TRUE(f.Register<Ping>("Ping").ok());
  EXPECT_EQ(f.Register<Ping>("Ping").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(f.Register<Ping>("Sequence").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(f.Register<Ping>("AlwaysSuccess").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(f.Register<Ping>("SubTree").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(f.Register<Ping>("Condition").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(f.Register<Ping>("").code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(f.Register<Ping>("has space").code(), StatusCode::kInvalidArgument);
  const Status bad = f.Register<BadPorts>("BadPorts");
  EXPECT_EQ(bad.code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(bad.message(), HasSubstr("node BadPorts: port \"n\" is declared twice"));
  EXPECT_EQ(f.Find("BadPorts"), nullptr);
  EXPECT_EQ(f.RegisteredIds(), std::vector<std::string>{"Ping"});
}

// As BT.CPP's registerScriptingEnum: the same name again is fine with the same value, refused
// with another one.
TEST(FactoryTest, AScriptingEnumNameKeepsItsValue) {
  Factory f;
  ASSERT_TRUE(f.RegisterScriptingEnum("RED", 0).ok());
  EXPECT_TRUE(f.RegisterScriptingEnum("RED", 0).ok());
  const Status again = f.RegisterScriptingEnum("RED", 1);
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists);
  EXPECT_THAT(again.message(), HasSubstr("scripting enum \"RED\" is already registered as 0"));
  EXPECT_FALSE(f.RegisterScriptingEnum("1st", 1).ok());
}

TEST(FactoryTest, ExportsAGrootTreeNodesModel) {
  Factory f;
  ASSERT_TRUE(testing::RegisterTaskDoubles(f).ok());
  const std::string xml = f.TreeNodesModelXml();
  EXPECT_THAT(xml, HasSubstr("<root BTCPP_format=\"4\">"));
  EXPECT_THAT(xml, HasSubstr("<Action ID=\"MoveRelative\">"));
  EXPECT_THAT(xml, HasSubstr(
                       "<input_port name=\"dx\" type=\"double\">relative x motion [m]</input_port>"));
  EXPECT_THAT(xml, HasSubstr("<input_port name=\"goal\" type=\"std::vector&lt;double&gt;\">"));
  EXPECT_THAT(xml, HasSubstr("<Condition ID=\"NotColliding\"/>"));
  // The model is itself a loadable document (with no tree it fails for that reason only).
  auto tree = Tree::FromText(xml, f, "model.xml");
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("no <BehaviorTree>"));
}

TEST(FactoryTest, TreeStaysUsableAfterTheFactoryIsDestroyed) {
  std::shared_ptr<const Tree> tree;
  {
    Factory f;
    ASSERT_TRUE(testing::RegisterFakes(f).ok());
    tree = *Tree::FromText(MainTree(R"(<Sequence><Cond name="C"/><Act name="A"/></Sequence>)"), f);
  }
  testing::ScriptHost host;
  auto instance = tree->Instantiate({.host = &host});
  ASSERT_TRUE(instance.ok()) << instance.status();
  EXPECT_EQ((*instance)->Tick(), NodeStatus::kSuccess);
  EXPECT_EQ(host.counters("A").starts, 1);
}

}  // namespace
}  // namespace btrl::bt
