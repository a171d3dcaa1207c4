// Specs of loading BT.CPP v4 XML: what loads, and that each kind of bad input fails with
// "file:line: reason" (and never a partial tree).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;
using testing::MainTree;

// An action with an int port, to misplace learn() on.
class CountAction : public SyncActionNode {
 public:
  explicit CountAction(const NodeInit& init) {}
  static PortList ProvidedPorts() { return {InputPort<int>("count", "how many")}; }

 protected:
  NodeStatus Run() override { return NodeStatus::kSuccess; }
};

class TreeCompilerTest : public ::testing::Test {
 protected:
  TreeCompilerTest() : factory_(testing::Harness().factory) {
    BTRL_CHECK(factory_.Register<CountAction>("Count").ok());
  }

  StatusOr<std::shared_ptr<const Tree>> Load(std::string_view xml) {
    return Tree::FromText(xml, factory_, "test.xml");
  }

  // Expects loading to fail with "test.xml:<line>: ..." containing `reason`.
  void ExpectError(std::string_view xml, int line, std::string_view reason) {
    auto tree = Load(xml);
    ASSERT_FALSE(tree.ok()) << "loaded, but expected: " << reason;
    EXPECT_EQ(tree.status().code(), StatusCode::kInvalidArgument);
    EXPECT_THAT(tree.status().message(), StartsWith("test.xml:" + std::to_string(line) + ": "));
    EXPECT_THAT(tree.status().message(), HasSubstr(std::string(reason)));
  }

  Factory factory_;
};

TEST_F(TreeCompilerTest, LoadsGenericAndDirectSpellingsNamesAndTolerableExtras) {
  auto tree = Load(R"(<?xml version="1.0"?>
<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <!-- a comment -->
  <BehaviorTree ID="MainTree" _description="demo">
    <Sequence name="top" _uid="7">
      <Action ID="Move" name="first" dx="0.1" dz="0.2"/>
      <Move dx="0.3" dz="0.4"/>
      <Condition ID="Cond"/>
      <Control ID="Fallback"><AlwaysSuccess/></Control>
      <Decorator ID="Inverter"><AlwaysFailure/></Decorator>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel><Action ID="Move"><input_port name="dx"/></Action></TreeNodesModel>
</root>)");
  ASSERT_TRUE(tree.ok()) << tree.status();
  EXPECT_EQ((*tree)->main_tree_id(), "MainTree");
  EXPECT_EQ((*tree)->node_count(), 8);
  EXPECT_EQ((*tree)->source_name(), "test.xml");
}

TEST_F(TreeCompilerTest, MissingFormatIsReadAsVersionFourAndSingleTreeIsMain) {
  auto tree = Load(R"(<root><BehaviorTree ID="Only"><AlwaysSuccess/></BehaviorTree></root>)");
  ASSERT_TRUE(tree.ok()) << tree.status();
  EXPECT_EQ((*tree)->main_tree_id(), "Only");
}

TEST_F(TreeCompilerTest, MalformedXmlNamesTheLine) {
  ExpectError("<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\">\n<Sequence>\n</BehaviorTree>\n</root>",
              3, "malformed XML");
  ExpectError("", 1, "malformed XML");
}

TEST_F(TreeCompilerTest, RejectsOtherFormatVersions) {
  ExpectError(R"(<root BTCPP_format="3"><BehaviorTree ID="M"><AlwaysSuccess/></BehaviorTree></root>)",
              1, "unsupported BTCPP_format=\"3\"");
}

TEST_F(TreeCompilerTest, RejectsAWrongDocumentStructure) {
  ExpectError("<tree/>", 1, "must be <root>");
  ExpectError("<root BTCPP_format=\"4\"/>", 1, "no <BehaviorTree>");
  ExpectError("<root>\n<Foo/>\n</root>", 2, "unexpected <Foo>");
  ExpectError("<root>\n<BehaviorTree ID=\"\"><AlwaysSuccess/></BehaviorTree>\n</root>", 2,
              "the ID is empty");
  ExpectError("<root>\n<BehaviorTree ID=\"Sequence\"><AlwaysSuccess/></BehaviorTree>\n</root>", 2,
              "is reserved");
  ExpectError("<root>\n<BehaviorTree ID=\"a tree\"><AlwaysSuccess/></BehaviorTree>\n</root>", 2,
              "is malformed");
  ExpectError(R"(<root>
<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
</root>)", 3, "defined twice");
  ExpectError("<root>\n<BehaviorTree ID=\"A\">\n<AlwaysSuccess/><AlwaysSuccess/>\n</BehaviorTree>\n</root>",
              2, "exactly one root node, has 2");
}

TEST_F(TreeCompilerTest, NeedsMainTreeToExecuteWhenThereAreSeveralTrees) {
  ExpectError(R"(<root BTCPP_format="4">
<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
<BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree>
</root>)", 1, "no main_tree_to_execute");
  ExpectError(R"(<root BTCPP_format="4" main_tree_to_execute="C">
<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
</root>)", 1, "names no BehaviorTree");
}

TEST_F(TreeCompilerTest, UnknownNodeIdNamesTheLineAndTheId) {
  ExpectError(MainTree("<Sequence>\n<AlwaysSuccess/>\n<MoveRelatve dx=\"1\"/>\n</Sequence>"), 5,
              "unknown node ID \"MoveRelatve\"");
}

TEST_F(TreeCompilerTest, ReportsErrorsInTreesThatAreNotExecuted) {
  ExpectError(R"(<root BTCPP_format="4" main_tree_to_execute="A">
<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
<BehaviorTree ID="B"><Nope/></BehaviorTree>
</root>)", 3, "unknown node ID \"Nope\"");
}

TEST_F(TreeCompilerTest, GenericTagMustMatchTheNodeKind) {
  ExpectError(MainTree(R"(<Condition ID="Sync"/>)"), 3, "<Condition ID=\"Sync\">: Sync is an Action node");
  ExpectError(MainTree(R"(<Action/>)"), 3, "needs an ID attribute");
}

TEST_F(TreeCompilerTest, ChecksTheNumberOfChildren) {
  ExpectError(MainTree("<Inverter/>"), 3, "decorator Inverter must have exactly one child, has 0");
  ExpectError(MainTree("<Inverter><AlwaysSuccess/><AlwaysSuccess/></Inverter>"), 3,
              "exactly one child, has 2");
  ExpectError(MainTree("<Sequence/>"), 3, "control node Sequence must have at least one child");
  ExpectError(MainTree("<Cond><AlwaysSuccess/></Cond>"), 3, "leaf node Cond must not have children");
  ExpectError(MainTree("<AlwaysSuccess><AlwaysSuccess/></AlwaysSuccess>"), 3,
              "leaf node AlwaysSuccess must not have children");
}

TEST_F(TreeCompilerTest, BadPortValueNamesNodePortAndReason) {
  ExpectError(MainTree("<Sequence>\n<Move dx=\"abc\" dz=\"0\"/>\n</Sequence>"), 4,
              "bad value for port 'dx' of Move: expected a number (double), got \"abc\"");
  ExpectError(MainTree(R"(<MoveTo goal="1.0;x"/>)"), 3, "port 'goal' of MoveTo");
  ExpectError(MainTree(R"(<Repeat num_cycles="2.5"><AlwaysSuccess/></Repeat>)"), 3,
              "expected an integer (int), got \"2.5\"");
  ExpectError(MainTree(R"(<Move dx="nan" dz="0"/>)"), 3, "port 'dx' of Move");
}

TEST_F(TreeCompilerTest, MissingRequiredPortIsAnError) {
  ExpectError(MainTree(R"(<Move dx="0.1"/>)"), 3,
              "missing required port 'dz' of Move (relative z motion [m])");
  ExpectError(MainTree(R"(<Timeout><AlwaysSuccess/></Timeout>)"), 3,
              "missing required port 'msec' of Timeout");
}

TEST_F(TreeCompilerTest, UnknownAttributeIsAnErrorLikeBtCpp) {
  ExpectError(MainTree(R"(<Move dx="0.1" dz="0" speed="2"/>)"), 3,
              "unknown attribute 'speed' in Move: it is not a port of Move (its ports are dx, dz)");
  ExpectError(MainTree(R"(<Sequence foo="1"><AlwaysSuccess/></Sequence>)"), 3,
              "unknown attribute 'foo' in Sequence");
}

TEST_F(TreeCompilerTest, DuplicateAttributeIsAnError) {
  // tinyxml2 rejects it as malformed XML.
  ExpectError(MainTree(R"(<Move dx="0.1" dx="0.2" dz="0"/>)"), 3, "malformed XML");
}

TEST_F(TreeCompilerTest, MalformedScriptedConditionsNameTheColumn) {
  ExpectError(MainTree(R"(<Cond _skipIf="x == "/>)"), 3, "Cond _skipIf=\"x == \": col 6");
}

// Writes an output and updates an inout port.
class Counter : public SyncActionNode {
 public:
  explicit Counter(const NodeInit&) {}
  static PortList ProvidedPorts() {
    return {BidirectionalPort<int>("n", "counter"), OutputPort<double>("out", "result")};
  }

 protected:
  NodeStatus Run() override { return NodeStatus::kSuccess; }
};

TEST_F(TreeCompilerTest, OutputPortsMustBeBlackboardReferencesOrBareKeys) {
  ASSERT_TRUE(factory_.Register<Counter>("Counter").ok());
  ExpectError(MainTree(R"(<Counter n="3"/>)"), 3,
              "port 'n' of Counter is an inout port: its value must be a blackboard reference");
  EXPECT_TRUE(Load(MainTree(R"(<Counter n="counter"/>)")).ok())
      << "BT.CPP reads a bare output value as the key";
  ExpectError(MainTree(R"(<Counter n="{n}" out="1.5"/>)"), 3,
              "port 'out' of Counter is an output port");
  EXPECT_TRUE(Load(MainTree(R"(<Counter n="{n}"/>)")).ok()) << "an output may stay unconnected";
  ExpectError(MainTree(R"(<Counter/>)"), 3, "missing required port 'n' of Counter");
}

TEST_F(TreeCompilerTest, ConflictingTypesOnOneBlackboardEntryAreAnError) {
  ExpectError(MainTree("<Sequence>\n<Move dx=\"{v}\" dz=\"0\"/>\n<Count count=\"{v}\"/>\n</Sequence>"),
              5, "port 'count' of Count has type int, but blackboard entry 'v' already has type double");
}

TEST_F(TreeCompilerTest, ParallelThresholdAboveChildrenIsAnError) {
  ExpectError(MainTree(R"(<Parallel success_count="3"><AlwaysSuccess/><AlwaysSuccess/></Parallel>)"),
              3, "Parallel: success_count 3 exceeds the 2 children");
  ExpectError(MainTree(R"(<Timeout msec="-5"><AlwaysSuccess/></Timeout>)"), 3, "msec must be >= 0");
}

TEST_F(TreeCompilerTest, UnknownSubTreeIdIsAnError) {
  ExpectError(MainTree("<Sequence>\n<SubTree ID=\"Missing\"/>\n</Sequence>"), 4,
              "unknown SubTree ID \"Missing\"");
  ExpectError(MainTree("<SubTree/>"), 3, "<SubTree> needs an ID");
  ExpectError(MainTree(R"(<Sequence><MainTree/></Sequence>)"), 3,
              "\"MainTree\" is a BehaviorTree: include it with <SubTree");
}

TEST_F(TreeCompilerTest, SubTreeSelfReferenceIsACycle) {
  ExpectError(MainTree("<Sequence>\n<AlwaysSuccess/>\n<SubTree ID=\"MainTree\"/>\n</Sequence>"), 5,
              "SubTree cycle: MainTree -> MainTree");
}

TEST_F(TreeCompilerTest, IndirectSubTreeCycleIsAnError) {
  ExpectError(R"(<root BTCPP_format="4" main_tree_to_execute="A">
<BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>
<BehaviorTree ID="B"><Sequence><SubTree ID="C"/></Sequence></BehaviorTree>
<BehaviorTree ID="C"><SubTree ID="A"/></BehaviorTree>
</root>)", 2, "SubTree cycle: B -> C -> A -> B");
}

TEST_F(TreeCompilerTest, SubTreeMustNotHaveChildren) {
  ExpectError(R"(<root BTCPP_format="4" main_tree_to_execute="A">
<BehaviorTree ID="A"><SubTree ID="B"><AlwaysSuccess/></SubTree></BehaviorTree>
<BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree>
</root>)", 2, "<SubTree> must not have children");
}

TEST_F(TreeCompilerTest, ExponentialSubTreeExpansionIsRefused) {
  std::string xml = "<root BTCPP_format=\"4\" main_tree_to_execute=\"T0\">\n";
  for (int i = 0; i < 20; ++i) {
    xml += "<BehaviorTree ID=\"T" + std::to_string(i) + "\"><Sequence><SubTree ID=\"T" +
           std::to_string(i + 1) + "\"/><SubTree ID=\"T" + std::to_string(i + 1) +
           "\"/></Sequence></BehaviorTree>\n";
  }
  xml += "<BehaviorTree ID=\"T20\"><AlwaysSuccess/></BehaviorTree>\n</root>";
  auto tree = Load(xml);
  ASSERT_FALSE(tree.ok());
  EXPECT_THAT(tree.status().message(), HasSubstr("more than 100000 nodes"));
}

TEST_F(TreeCompilerTest, LearnNeedsTwoFiniteOrderedBounds) {
  ExpectError(MainTree(R"xml(<Move dx="learn()" dz="0"/>)xml"), 3, "exactly two bounds");
  ExpectError(MainTree(R"xml(<Move dx="learn(0.5)" dz="0"/>)xml"), 3, "exactly two bounds");
  ExpectError(MainTree(R"xml(<Move dx="learn(0.5, 0.5)" dz="0"/>)xml"), 3,
              "lower bound must be below the upper bound");
  ExpectError(MainTree(R"xml(<Move dx="learn(1, -1)" dz="0"/>)xml"), 3, "lower bound must be below");
  ExpectError(MainTree(R"xml(<Move dx="learn(nan, 1)" dz="0"/>)xml"), 3, "must be finite numbers");
  ExpectError(MainTree(R"xml(<Move dx="learn(a, b)" dz="0"/>)xml"), 3, "must be finite numbers");
  ExpectError(MainTree(R"xml(<Move dx="learn(0, inf)" dz="0"/>)xml"), 3, "must be finite numbers");
  ExpectError(MainTree(R"xml(<Move dx="learn(0, 1" dz="0"/>)xml"), 3, "malformed learn()");
}

TEST_F(TreeCompilerTest, LearnOnlyOnActionNodesDoublePorts) {
  ExpectError(MainTree(R"xml(<ContactForceAbove threshold="learn(0, 5)"/>)xml"), 3,
              "only allowed on Action Nodes, and ContactForceAbove is a Condition node");
  ExpectError(MainTree(R"xml(<Count count="learn(0, 5)"/>)xml"), 3,
              "learn() on port 'count' of Count: needs a double input port, but it is input int");
  ExpectError(MainTree(R"xml(<Repeat num_cycles="learn(0, 5)"><AlwaysSuccess/></Repeat>)xml"), 3,
              "Repeat is a Decorator node");
}

TEST_F(TreeCompilerTest, LearnCannotBePassedThroughASubTree) {
  ExpectError(R"xml(<root BTCPP_format="4" main_tree_to_execute="A">
<BehaviorTree ID="A"><SubTree ID="B" dx="learn(0, 1)"/></BehaviorTree>
<BehaviorTree ID="B"><Move dx="{dx}" dz="0"/></BehaviorTree>
</root>)xml", 2, "learn() cannot be passed through a SubTree");
}

// What BehaviorTree.CPP 4.x's XML parser refuses (VerifyXML, loadSubtreeModel, createNodeFromXML,
// recursivelyCreateSubtree and the 4.8.4 name rules), btrl refuses with the element's line.
TEST_F(TreeCompilerTest, RefusesASecondTreeNodesModel) {
  ExpectError(R"(<root BTCPP_format="4">
<BehaviorTree ID="M"><AlwaysSuccess/></BehaviorTree>
<TreeNodesModel/>
<TreeNodesModel/>
</root>)", 4, "a second <TreeNodesModel> (the first is at line 3)");
}

TEST_F(TreeCompilerTest, RefusesBadSubTreeModels) {
  const auto doc = [](const std::string& model) {
    return "<root BTCPP_format=\"4\">\n<BehaviorTree ID=\"M\"><AlwaysSuccess/></BehaviorTree>\n"
           "<TreeNodesModel>\n" + model + "\n</TreeNodesModel>\n</root>";
  };
  ExpectError(doc("<SubTree><input_port name=\"a\"/></SubTree>"), 4, "needs an ID attribute");
  ExpectError(doc("<SubTree ID=\"M\">\n<input_port default=\"1\"/></SubTree>"), 5,
              "<input_port> of the SubTree model \"M\" needs a name attribute");
  for (const char* bad : {"1st", "name", "ID", "_autoremap", "_skipIf", "a.b", "a b", "a/b"}) {
    ExpectError(doc(std::string("<SubTree ID=\"M\"><output_port name=\"") + bad + "\"/></SubTree>"),
                4, "not a valid port name");
  }
  ExpectError(doc("<SubTree ID=\"M\">\n<input_port name=\"a\"/>\n<inout_port name=\"a\"/></SubTree>"),
              6, "port \"a\" is declared twice in the SubTree model \"M\" (also at line 5)");
  // Groot2's metadata and a well-formed model load.
  auto ok = Load(doc("<SubTree ID=\"M\"><input_port name=\"goal-2\" default=\"3\"/>"
                     "<MetadataFields/></SubTree><Action ID=\"Move\"/>"));
  EXPECT_TRUE(ok.ok()) << ok.status();
}

TEST_F(TreeCompilerTest, AnAnonymousTreeMustBeAloneInItsDocument) {
  ExpectError(R"(<root BTCPP_format="4" main_tree_to_execute="A">
<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>
<BehaviorTree><AlwaysFailure/></BehaviorTree>
</root>)", 3, "needs an ID attribute");
  // Beside a TreeNodesModel it is still the main tree.
  auto ok = Load(R"(<root BTCPP_format="4"><BehaviorTree><AlwaysSuccess/></BehaviorTree>
<TreeNodesModel><Action ID="Move"/></TreeNodesModel></root>)");
  ASSERT_TRUE(ok.ok()) << ok.status();
  EXPECT_EQ((*ok)->main_tree_id(), "BehaviorTree_0");
}

TEST_F(TreeCompilerTest, TreeIdsFollowBtCppNameRules) {
  ExpectError("<root>\n<BehaviorTree ID=\"Count\"><AlwaysSuccess/></BehaviorTree>\n</root>", 2,
              "is the ID of a registered node");
  ExpectError("<root>\n<BehaviorTree ID=\"Root\"><AlwaysSuccess/></BehaviorTree>\n</root>", 2,
              "is reserved");
  for (const char* bad : {"nav.main", "a:b", "a*", "x|y", "p/q", "a\tb"}) {
    ExpectError(std::string("<root>\n<BehaviorTree ID=\"") + bad +
                    "\"><AlwaysSuccess/></BehaviorTree>\n</root>",
                2, "is malformed");
  }
  for (const char* good : {"Navigate_Main", "pick-and-place", "2nd_try", "Fahrt_\xc3\xbc"}) {
    auto t = Load(std::string("<root><BehaviorTree ID=\"") + good +
                  "\"><AlwaysSuccess/></BehaviorTree></root>");
    EXPECT_TRUE(t.ok()) << good << ": " << t.status();
  }
}

TEST_F(TreeCompilerTest, OnlyGenericTagsTakeAnIdAttribute) {
  ExpectError(MainTree(R"(<Sequence ID="Sequence"><AlwaysSuccess/></Sequence>)"), 3,
              "<Sequence ID=\"Sequence\">: the ID attribute is allowed only on");
  ExpectError(MainTree(R"(<AlwaysSuccess ID="x"/>)"), 3, "the ID attribute is allowed only on");
}

TEST_F(TreeCompilerTest, ASubTreeModelPortWithoutDefaultMustBeRemapped) {
  const std::string doc = R"(<root BTCPP_format="4" main_tree_to_execute="M">
<BehaviorTree ID="M">
  <SubTree ID="Sub" %ATTRS%/>
</BehaviorTree>
<BehaviorTree ID="Sub"><Move dx="{x}" dz="{z}"/></BehaviorTree>
<TreeNodesModel>
  <SubTree ID="Sub"><input_port name="x"/><input_port name="z" default="0.5"/></SubTree>
</TreeNodesModel>
</root>)";
  const auto with = [&](const std::string& attrs) {
    std::string d = doc;
    d.replace(d.find("%ATTRS%"), 7, attrs);
    return d;
  };
  ExpectError(with(""), 3, "does not remap port 'x', which the tree's <TreeNodesModel> model "
                           "declares without a default");
  EXPECT_TRUE(Load(with("x=\"0.25\"")).ok());
  EXPECT_TRUE(Load(with("x=\"{x}\" z=\"{z}\"")).ok());
  auto auto_remapped = Load(with("_autoremap=\"true\""));
  EXPECT_TRUE(auto_remapped.ok()) << auto_remapped.status();
}

TEST_F(TreeCompilerTest, TwoSubTreesOfATreeMayNotShareAName) {
  const std::string doc = R"(<root BTCPP_format="4" main_tree_to_execute="M">
<BehaviorTree ID="M">
  <Sequence>
    <SubTree ID="Leaf" name="%A%"/>
    <Fallback>
      <SubTree ID="Leaf" name="%B%"/>
    </Fallback>
    <SubTree ID="Mid" name="m1"/>
    <SubTree ID="Mid" name="m2"/>
    <SubTree ID="Leaf"/>
    <SubTree ID="Leaf"/>
  </Sequence>
</BehaviorTree>
<BehaviorTree ID="Mid"><SubTree ID="Leaf" name="inner"/></BehaviorTree>
<BehaviorTree ID="Leaf"><AlwaysSuccess/></BehaviorTree>
</root>)";
  const auto names = [&](const std::string& a, const std::string& b) {
    std::string d = doc;
    d.replace(d.find("%A%"), 3, a);
    d.replace(d.find("%B%"), 3, b);
    return d;
  };
  // Even under different parents; "m1/inner" and "m2/inner" differ, unnamed ones never clash.
  ExpectError(names("left", "left"), 6,
              "two SubTree instances named \"left\" in tree \"M\" (the other at line 4)");
  auto ok = Load(names("left", "right"));
  EXPECT_TRUE(ok.ok()) << ok.status();
  // An empty name gives the main tree's own path.
  ExpectError(names("", "right"), 4, "two SubTree instances named \"\"");
}

TEST_F(TreeCompilerTest, FromFileReportsAMissingFile) {
  auto tree = Tree::FromFile("/nonexistent/tree.xml", factory_);
  ASSERT_FALSE(tree.ok());
  EXPECT_EQ(tree.status().code(), StatusCode::kNotFound);
  EXPECT_THAT(tree.status().message(), HasSubstr("/nonexistent/tree.xml"));
}

}  // namespace
}  // namespace btrl::bt
