// Specs of learnable ports in BT.CPP-loadable form ({theta_i_port} entries declared learn(lo, hi)
// in the tree's TreeNodesModel model) and of ExportForBehaviorTreeCpp (`btrl export`).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "core/bt/export.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ContainsRegex;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::Not;

std::string DeployTree(const std::string& file) {
  const char* env = std::getenv("BTRL_SOURCE_DIR");
  const std::string root = env != nullptr ? env : BTRL_SOURCE_DIR_DEFAULT;
  std::ifstream in(root + "/deploy/trees/" + file);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Factory TaskFactory() {
  Factory f;
  BTRL_CHECK(testing::RegisterTaskDoubles(f).ok());
  return f;
}

void ExpectSameSpace(const ParameterSpace& a, const ParameterSpace& b) {
  ASSERT_EQ(a.ComponentNames(), b.ComponentNames());
  for (int i = 0; i < a.size(); ++i) {
    const auto& ca = a.actions()[i].components;
    const auto& cb = b.actions()[i].components;
    for (size_t k = 0; k < ca.size(); ++k) {
      EXPECT_EQ(ca[k].lo, cb[k].lo);
      EXPECT_EQ(ca[k].hi, cb[k].hi);
    }
    EXPECT_EQ(a.actions()[i].path, b.actions()[i].path);
  }
}

TEST(LearnableEntryTest, AnEntryDeclaredLearnableInTheModelIsALearnablePort) {
  const Factory f = TaskFactory();
  auto shorthand = Tree::FromText(testing::MainTree(
      R"xml(<MoveRelative dx="learn(-0.5, 0.5)" dz="learn(0, 0.2)"/>)xml"), f);
  auto entries = Tree::FromText(R"xml(<root BTCPP_format="4">
  <BehaviorTree ID="MainTree"><MoveRelative dx="{theta_1_dx}" dz="{theta_1_dz}"/></BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="MainTree">
      <input_port name="theta_1_dx" type="double">learn(-0.5, 0.5)</input_port>
      <input_port name="theta_1_dz" type="double">learn(0, 0.2)</input_port>
    </SubTree>
  </TreeNodesModel>
</root>)xml", f);
  ASSERT_TRUE(shorthand.ok()) << shorthand.status();
  ASSERT_TRUE(entries.ok()) << entries.status();
  EXPECT_THAT((*entries)->parameter_space().ComponentNames(), ElementsAre("1.dx", "1.dz"));
  ExpectSameSpace((*shorthand)->parameter_space(), (*entries)->parameter_space());
}

TEST(ExportTest, EntryModeKeepsTheParameterSpaceAndLeavesNoLearnCall) {
  const Factory f = TaskFactory();
  for (const char* file : {"obstacle2d_k3.xml", "obstacle2d-forbidden_k6.xml", "pivoting.xml"}) {
    SCOPED_TRACE(file);
    const std::string xml = DeployTree(file);
    auto out = ExportForBehaviorTreeCpp(xml, f, file);
    ASSERT_TRUE(out.ok()) << out.status();
    EXPECT_THAT(*out, Not(ContainsRegex("=\"learn\\([-0-9]"))) << "no learn() port value left";
    EXPECT_THAT(*out, HasSubstr("dx=\"{theta_1_dx}\""));
    EXPECT_THAT(*out, HasSubstr("<input_port name=\"theta_1_dx\" type=\"double\">learn("));
    auto before = Tree::FromText(xml, f, file);
    auto after = Tree::FromText(*out, f, file);
    ASSERT_TRUE(before.ok() && after.ok());
    ExpectSameSpace((*before)->parameter_space(), (*after)->parameter_space());
  }
}

TEST(ExportTest, TheShorthandBecomesDeclaredEntries) {
  const Factory f = TaskFactory();
  const std::string xml = testing::MainTree(
      R"xml(<Sequence><MoveRelative dx="learn(-0.5, 0.5)" dz="0"/><MoveTo goal="1;0"/>)xml"
      R"xml(<MoveRelative dx="learn(-1, 1)" dz="learn(0, 0.2)"/></Sequence>)xml");
  auto out = ExportForBehaviorTreeCpp(xml, f, "short");
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_THAT(*out, HasSubstr("dx=\"{theta_1_dx}\" dz=\"0\""));
  EXPECT_THAT(*out, HasSubstr("dx=\"{theta_2_dx}\" dz=\"{theta_2_dz}\""));
  EXPECT_THAT(*out, HasSubstr("<input_port name=\"theta_2_dz\" type=\"double\">learn(0, 0.2)"));
  auto before = Tree::FromText(xml, f);
  auto after = Tree::FromText(*out, f);
  ASSERT_TRUE(before.ok() && after.ok()) << after.status();
  ExpectSameSpace((*before)->parameter_space(), (*after)->parameter_space());
}

// Stock BT.CPP refuses a <SubTree> that leaves a model port without default unmapped, so a
// SubTree's learnable entries get the root entry (which the policy node writes) as default.
TEST(ExportTest, ASubTreesLearnableEntriesDefaultToTheRootEntry) {
  const Factory f = TaskFactory();
  const std::string xml = R"xml(<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M"><Sequence><MoveRelative dx="learn(0, 1)" dz="0"/><SubTree ID="S"/></Sequence></BehaviorTree>
  <BehaviorTree ID="S"><MoveRelative dx="learn(-1, 1)" dz="learn(0, 0.5)"/></BehaviorTree>
</root>)xml";
  auto out = ExportForBehaviorTreeCpp(xml, f, "sub");
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_THAT(*out, HasSubstr(R"(<input_port name="theta_2_dx" type="double" default="{@theta_2_dx}">learn(-1, 1))"));
  EXPECT_THAT(*out, HasSubstr(R"(<input_port name="theta_1_dx" type="double">learn(0, 1))"))
      << "the main tree's entries need no default";
  auto before = Tree::FromText(xml, f);
  auto after = Tree::FromText(*out, f);
  ASSERT_TRUE(before.ok() && after.ok()) << after.status();
  ExpectSameSpace((*before)->parameter_space(), (*after)->parameter_space());
}

TEST(ExportTest, ThetaModeWritesClampedLiterals) {
  const Factory f = TaskFactory();
  const std::string xml = DeployTree("obstacle2d_k3.xml");
  auto out = ExportForBehaviorTreeCpp(xml, f, "k3", {.theta = {0.1, 0.2, -0.3, 0.4, 9, -9}});
  ASSERT_TRUE(out.ok()) << out.status();
  EXPECT_THAT(*out, HasSubstr("dx=\"0.1\" dz=\"0.2\""));
  EXPECT_THAT(*out, HasSubstr("dx=\"-0.3\" dz=\"0.4\""));
  EXPECT_THAT(*out, HasSubstr("dx=\"0.5\" dz=\"-0.5\"")) << "clamped to the bounds";
  EXPECT_THAT(*out, Not(HasSubstr("theta_1_dx")));
  auto back = Tree::FromText(*out, f);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ((*back)->parameter_space().size(), 0);
}

TEST(ExportTest, RefusesAThetaOfTheWrongSizeAndAnAmbiguousSubTree) {
  const Factory f = TaskFactory();
  auto wrong = ExportForBehaviorTreeCpp(DeployTree("obstacle2d_k3.xml"), f, "k3", {.theta = {1}});
  ASSERT_FALSE(wrong.ok());
  EXPECT_THAT(wrong.status().message(), HasSubstr("theta has 1 values, the tree has 6"));
  auto twice = ExportForBehaviorTreeCpp(R"xml(<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M"><Sequence><SubTree ID="S"/><SubTree ID="S"/></Sequence></BehaviorTree>
  <BehaviorTree ID="S"><MoveRelative dx="learn(-1, 1)" dz="0"/></BehaviorTree>
</root>)xml", f, "twice");
  ASSERT_FALSE(twice.ok());
  EXPECT_THAT(twice.status().message(), HasSubstr("used more than once"));
}

}  // namespace
}  // namespace btrl::bt
