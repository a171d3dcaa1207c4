// The shipped trees under deploy/trees load with the task nodes' IDs and ports, and expose the
// parameter spaces the experiments expect (SPEC.md section 2).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/bt/parameter_source.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAreArray;

std::string TreePath(const std::string& file) {
  const char* env = std::getenv("BTRL_SOURCE_DIR");
  const std::string root = env != nullptr ? env : BTRL_SOURCE_DIR_DEFAULT;
  return root + "/deploy/trees/" + file;
}

std::shared_ptr<const Tree> LoadTree(const std::string& file) {
  Factory f;
  BTRL_CHECK(testing::RegisterTaskDoubles(f).ok());
  auto tree = Tree::FromFile(TreePath(file), f);
  BTRL_CHECK(tree.ok()) << tree.status();
  return *tree;
}

void ExpectComponent(const ParamComponent& c, const std::string& name, double lo, double hi) {
  EXPECT_EQ(c.name, name);
  EXPECT_DOUBLE_EQ(c.lo, lo);
  EXPECT_DOUBLE_EQ(c.hi, hi);
}

// Always picks the middle of each range.
class MidpointSource : public ParameterSource {
 public:
  Status SelectParameters(const ParameterizedAction& an, std::span<double> theta) override {
    ++calls;
    for (size_t k = 0; k < theta.size(); ++k) {
      theta[k] = 0.5 * (an.components[k].lo + an.components[k].hi);
    }
    return Status::Ok();
  }
  int calls = 0;
};

class ObstacleTreeTest : public ::testing::TestWithParam<std::tuple<const char*, int>> {};

TEST_P(ObstacleTreeTest, HasKLearnedMovesOfTwoComponentsInMinusHalfToHalf) {
  const auto [prefix, k] = GetParam();
  auto tree = LoadTree(std::string(prefix) + "_k" + std::to_string(k) + ".xml");
  const ParameterSpace& space = tree->parameter_space();
  EXPECT_EQ(space.size(), k);
  EXPECT_EQ(space.max_components(), 2);
  EXPECT_EQ(space.total_components(), 2 * k);
  std::vector<std::string> names;
  for (int i = 1; i <= k; ++i) {
    names.push_back(std::to_string(i) + ".dx");
    names.push_back(std::to_string(i) + ".dz");
    const ParameterizedAction& a = space.actions()[i - 1];
    EXPECT_EQ(a.index, i);
    EXPECT_EQ(a.node_id, "MoveRelative");
    EXPECT_EQ(a.path, "MainTree/ReactiveSequence/Sequence/MoveRelative[" + std::to_string(i) + "]");
    ASSERT_EQ(a.components.size(), 2u);
    ExpectComponent(a.components[0], "dx", -0.5, 0.5);
    ExpectComponent(a.components[1], "dz", -0.5, 0.5);
  }
  EXPECT_THAT(space.ComponentNames(), ElementsAreArray(names));

  // Each MoveRelative asks for parameters once, then MoveTo finishes the tree.
  MidpointSource source;
  auto episode = *tree->Instantiate({.params = &source});
  NodeStatus s = NodeStatus::kRunning;
  int ticks = 0;
  while (s == NodeStatus::kRunning && ticks < 100) {
    s = episode->Tick();
    ++ticks;
  }
  EXPECT_EQ(s, NodeStatus::kSuccess) << episode->error();
  EXPECT_EQ(source.calls, k);
  EXPECT_EQ(ticks, k + 1 + 1);  // each double runs one tick; the last tick finishes MoveTo
}

INSTANTIATE_TEST_SUITE_P(
    AllK, ObstacleTreeTest,
    ::testing::Combine(::testing::Values("obstacle2d", "obstacle2d-forbidden"),
                       ::testing::Values(3, 4, 5, 6)),
    [](const auto& info) {
      std::string name = std::string(std::get<0>(info.param)) + "_k" +
                         std::to_string(std::get<1>(info.param));
      for (char& c : name) c = (c == '-') ? '_' : c;
      return name;
    });

TEST(ForbiddenTreeTest, ChecksTheForbiddenRegionEveryTickAsSecondChild) {
  std::ifstream in(TreePath("obstacle2d-forbidden_k3.xml"));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const size_t colliding = text.find("<NotColliding/>");
  const size_t forbidden = text.find("<NotInForbiddenRegion/>");
  const size_t sequence = text.find("<Sequence>");
  ASSERT_NE(forbidden, std::string::npos);
  EXPECT_LT(colliding, forbidden);
  EXPECT_LT(forbidden, sequence);
}

TEST(PivotingTreeTest, HasThreeLearnedActionsAndFiveComponents) {
  auto tree = LoadTree("pivoting.xml");
  const ParameterSpace& space = tree->parameter_space();
  EXPECT_EQ(space.size(), 3);
  EXPECT_EQ(space.max_components(), 2);
  EXPECT_EQ(space.total_components(), 5);
  EXPECT_THAT(space.ComponentNames(),
              ElementsAreArray({"1.dx", "1.dz", "2.dx", "2.dz", "3.dz"}));
  const auto& a = space.actions();
  EXPECT_EQ(a[0].node_id, "MoveRelative");
  EXPECT_EQ(a[1].node_id, "MoveRelative");
  EXPECT_EQ(a[2].node_id, "MoveToX");
  ExpectComponent(a[0].components[0], "dx", 0.01, 0.05);
  ExpectComponent(a[0].components[1], "dz", 0.06, 0.16);
  ExpectComponent(a[1].components[0], "dx", 0.08, 0.18);
  ExpectComponent(a[1].components[1], "dz", 0.00, 0.10);
  ExpectComponent(a[2].components[0], "dz", -0.02, 0.05);
}

TEST(DeployTreesTest, EveryShippedTreeLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(TreePath(""))) {
    if (entry.path().extension() != ".xml") continue;
    Factory f;
    ASSERT_TRUE(testing::RegisterTaskDoubles(f).ok());
    auto tree = Tree::FromFile(entry.path().string(), f);
    EXPECT_TRUE(tree.ok()) << tree.status();
    ++count;
  }
  EXPECT_GE(count, 9);
}

}  // namespace
}  // namespace btrl::bt
