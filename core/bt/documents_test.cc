// Specs of BT.CPP v4 documents: anonymous trees, choosing the main tree, <include> relative to
// the including file (with cycle detection), several documents registered in one factory and a
// tree created by ID, TreeNodesModel <SubTree> port defaults, refused tree IDs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::Harness;
using testing::S;

// A fresh directory under the test's temp dir for include files.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("btrl_docs_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  std::string Write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p) << text;
    return p.string();
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path path_;
};

std::unique_ptr<TreeInstance> Instance(const StatusOr<std::shared_ptr<const Tree>>& tree,
                                       Harness& h) {
  BTRL_CHECK(tree.ok()) << tree.status();
  auto inst = (*tree)->Instantiate({.host = &h.host, .clock = &h.clock});
  BTRL_CHECK(inst.ok()) << inst.status();
  return std::move(inst).value();
}

TEST(DocumentTest, ASingleBehaviorTreeWithoutIdIsTheMainTree) {
  Harness h;
  auto tree = Tree::FromText(R"(<root BTCPP_format="4"><BehaviorTree><Sync name="A"/></BehaviorTree></root>)",
                             h.factory);
  ASSERT_TRUE(tree.ok()) << tree.status();
  EXPECT_EQ(Instance(tree, h)->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("A:run"));
}

constexpr const char* kTwoTrees = R"(<root BTCPP_format="4">
  <BehaviorTree ID="A"><Sync name="InA"/></BehaviorTree>
  <BehaviorTree ID="B"><Sync name="InB"/></BehaviorTree>
</root>)";

TEST(DocumentTest, TheCallerPicksOneOfSeveralTrees) {
  Harness h;
  EXPECT_FALSE(Tree::FromText(kTwoTrees, h.factory).ok()) << "ambiguous without a choice";
  auto b = Tree::FromText(kTwoTrees, h.factory, "two.xml", "B");
  ASSERT_TRUE(b.ok()) << b.status();
  EXPECT_EQ((*b)->main_tree_id(), "B");
  Instance(b, h)->Tick();
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("InB:run"));
  auto missing = Tree::FromText(kTwoTrees, h.factory, "two.xml", "C");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("no BehaviorTree \"C\" (defined: A, B)"));
}

TEST(DocumentTest, IncludeIsRelativeToTheIncludingFile) {
  Harness h;
  TempDir dir;
  dir.Write("sub/leaf.xml", R"(<root BTCPP_format="4"><BehaviorTree ID="Leaf"><Sync name="L"/></BehaviorTree></root>)");
  dir.Write("sub/mid.xml", R"(<root BTCPP_format="4"><include path="leaf.xml"/>
    <BehaviorTree ID="Mid"><Sequence><SubTree ID="Leaf"/><Sync name="M"/></Sequence></BehaviorTree></root>)");
  const std::string main = dir.Write("main.xml", R"(<root BTCPP_format="4" main_tree_to_execute="Main">
    <include path="sub/mid.xml"/>
    <BehaviorTree ID="Main"><SubTree ID="Mid"/></BehaviorTree></root>)");
  auto tree = Tree::FromFile(main, h.factory);
  ASSERT_TRUE(tree.ok()) << tree.status();
  EXPECT_EQ(Instance(tree, h)->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("L:run", "M:run"));
}

TEST(DocumentTest, IncludeCyclesAndMissingFilesAreErrors) {
  Harness h;
  TempDir dir;
  dir.Write("a.xml", R"(<root BTCPP_format="4"><include path="b.xml"/><BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree></root>)");
  dir.Write("b.xml", R"(<root BTCPP_format="4"><include path="a.xml"/><BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree></root>)");
  const std::string self = dir.Write("self.xml", R"(<root><include path="self.xml"/><BehaviorTree><AlwaysSuccess/></BehaviorTree></root>)");
  const std::string missing = dir.Write("m.xml", R"(<root>
<include path="nope.xml"/><BehaviorTree><AlwaysSuccess/></BehaviorTree></root>)");
  auto cyc = Tree::FromFile(dir.Write("top.xml", R"(<root><include path="a.xml"/><BehaviorTree ID="T"><AlwaysSuccess/></BehaviorTree></root>)"),
                            h.factory, "T");
  ASSERT_FALSE(cyc.ok());
  EXPECT_THAT(cyc.status().message(), HasSubstr("includes itself"));
  auto s = Tree::FromFile(self, h.factory);
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.status().message(), HasSubstr("includes itself"));
  auto m = Tree::FromFile(missing, h.factory);
  ASSERT_FALSE(m.ok());
  EXPECT_THAT(m.status().message(), HasSubstr("m.xml:2: <include path=\"nope.xml\">: cannot open"));
}

TEST(DocumentTest, RegisteredDocumentsShareSubTreesAndCreateTreesById) {
  Harness h;
  ASSERT_TRUE(h.factory.RegisterBehaviorTreeFromText(R"(<root BTCPP_format="4">
    <BehaviorTree ID="Grasp"><Sequence><Sync name="Open"/><Sync name="Close"/></Sequence></BehaviorTree>
  </root>)", "grasp.xml").ok());
  ASSERT_TRUE(h.factory.RegisterBehaviorTreeFromText(R"(<root BTCPP_format="4">
    <BehaviorTree ID="Pick"><Sequence><Sync name="Approach"/><SubTree ID="Grasp"/></Sequence></BehaviorTree>
  </root>)", "pick.xml").ok());
  EXPECT_THAT(h.factory.RegisteredBehaviorTrees(), ElementsAre("Grasp", "Pick"));
  auto again = h.factory.RegisterBehaviorTreeFromText(
      R"(<root><BehaviorTree ID="Pick"><AlwaysSuccess/></BehaviorTree></root>)", "dup.xml");
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists);
  auto pick = Tree::Create(h.factory, "Pick");
  EXPECT_EQ(Instance(pick, h)->Tick(), S);
  EXPECT_THAT(h.host.TakeLog(), ElementsAre("Approach:run", "Open:run", "Close:run"));
  // A tree parsed from text may use a registered tree as a SubTree.
  auto main = Tree::FromText(testing::MainTree(R"(<SubTree ID="Grasp"/>)"), h.factory);
  EXPECT_EQ(Instance(main, h)->Tick(), S);
}

TEST(DocumentTest, SubTreePortDefaultsFromTheTreeNodesModel) {
  Harness h;
  auto tree = Tree::FromText(R"(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence>
      <SubTree ID="Go" dz="{z}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Go"><Move name="M" dx="{dx}" dz="{dz}"/></BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="Go">
      <input_port name="dx" default="0.25"/>
      <input_port name="dz" default="9"/>
    </SubTree>
  </TreeNodesModel>
</root>)", h.factory);
  auto inst = Instance(tree, h);
  ASSERT_TRUE(inst->blackboard().Set<double>("z", 0.5).ok());
  EXPECT_EQ(inst->Tick(), S) << inst->error();
  EXPECT_THAT(h.host.log(), ElementsAre("M:start dx=0.25 dz=0.5")) << "dz is remapped: no default";
}

TEST(DocumentTest, ReservedAndMalformedTreeIdsAreRefused) {
  Harness h;
  // BT.CPP's 4.8.4 rules: no blank, control character or < > & " ' / \ : * ? | . and not Root.
  for (const char* id : {"Sequence", "SubTree", "root", "Root", "has space", "pick.v2", "a:b"}) {
    auto t = Tree::FromText(std::string("<root><BehaviorTree ID=\"") + id +
                                "\"><AlwaysSuccess/></BehaviorTree></root>",
                            h.factory);
    EXPECT_FALSE(t.ok()) << id;
  }
  for (const char* id : {"pick-and-place-v2", "1abc", "a{b}"}) {
    EXPECT_TRUE(Tree::FromText(std::string("<root><BehaviorTree ID=\"") + id +
                                   "\"><AlwaysSuccess/></BehaviorTree></root>",
                               h.factory).ok())
        << id;
  }
}

}  // namespace
}  // namespace btrl::bt
