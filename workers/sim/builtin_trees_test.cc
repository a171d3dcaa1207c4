// The built-in trees are BehaviorTree.CPP v4 files that Groot can open and edit: besides loading
// in our engine, each one's <TreeNodesModel> declares every non-built-in node it uses, with the
// kind and the ports our registered task nodes really have, and every attribute a node carries
// is one of those ports (what BehaviorTree.CPP checks when it loads a file).
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <map>
#include <set>
#include <string>

#include "core/bt/factory.h"
#include "workers/sim/builtin_trees.h"
#include "workers/sim/obstacle2d_nodes.h"

namespace btrl::sim {
namespace {

struct ModelEntry {
  std::string kind;  // "Action" | "Condition"
  std::set<std::string> ports;
};

// BehaviorTree.CPP v4's built-in nodes used in our trees (and their ports).
const std::map<std::string, std::set<std::string>>& Builtins() {
  static const auto* b = new std::map<std::string, std::set<std::string>>{
      {"Sequence", {}},           {"SequenceWithMemory", {}}, {"ReactiveSequence", {}},
      {"Fallback", {}},           {"ReactiveFallback", {}},   {"Parallel", {"success_count", "failure_count"}},
      {"Inverter", {}},           {"ForceSuccess", {}},       {"ForceFailure", {}},
      {"RetryUntilSuccessful", {"num_attempts"}}, {"Repeat", {"num_cycles"}},
      {"KeepRunningUntilFailure", {}}, {"Timeout", {"msec"}}, {"Delay", {"delay_msec"}},
      {"AlwaysSuccess", {}},      {"AlwaysFailure", {}},      {"SubTree", {"ID", "_autoremap"}}};
  return *b;
}

std::map<std::string, ModelEntry> ReadModel(const tinyxml2::XMLElement* root) {
  std::map<std::string, ModelEntry> model;
  const tinyxml2::XMLElement* m = root->FirstChildElement("TreeNodesModel");
  if (m == nullptr) return model;
  for (const auto* e = m->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    ModelEntry entry{e->Name(), {}};
    for (const auto* p = e->FirstChildElement(); p != nullptr; p = p->NextSiblingElement()) {
      if (const char* n = p->Attribute("name")) entry.ports.insert(n);
    }
    model[e->Attribute("ID") ? e->Attribute("ID") : ""] = entry;
  }
  return model;
}

void CheckNodes(const tinyxml2::XMLElement* e, const std::map<std::string, ModelEntry>& model,
                const bt::Factory& factory, const std::string& tree, int* leaves) {
  for (; e != nullptr; e = e->NextSiblingElement()) {
    const std::string id = e->Name();
    std::set<std::string> allowed;
    if (auto b = Builtins().find(id); b != Builtins().end()) {
      allowed = b->second;
    } else {
      ++*leaves;
      auto m = model.find(id);
      ASSERT_NE(m, model.end()) << tree << ": <TreeNodesModel> does not declare " << id;
      allowed = m->second.ports;
      if (auto manifest = factory.Find(id)) {  // a node we register: the model must match it
        std::set<std::string> real;
        for (const bt::PortInfo& p : manifest->ports) real.insert(p.name());
        EXPECT_EQ(m->second.ports, real) << tree << ": ports of " << id;
        const bool condition = manifest->kind == bt::LeafKind::kCondition;
        EXPECT_EQ(m->second.kind, condition ? "Condition" : "Action") << tree << ": kind of " << id;
      }
    }
    for (const auto* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
      const std::string name = a->Name();
      if (name == "name" || name.rfind('_', 0) == 0) continue;
      EXPECT_TRUE(allowed.count(name)) << tree << ": " << id << " has attribute '" << name
                                       << "' that is not a declared port";
    }
    CheckNodes(e->FirstChildElement(), model, factory, tree, leaves);
  }
}

TEST(BuiltinTreesTest, EveryTreeDeclaresItsNodesForGrootAndBehaviorTreeCpp) {
  bt::Factory factory;
  ASSERT_TRUE(RegisterObstacle2dNodes(factory).ok());
  int trees = 0;
  for (const BuiltinTreeText& t : BuiltinTrees()) {
    SCOPED_TRACE(t.name);
    tinyxml2::XMLDocument doc;
    ASSERT_EQ(doc.Parse(t.xml), tinyxml2::XML_SUCCESS);
    const tinyxml2::XMLElement* root = doc.FirstChildElement("root");
    ASSERT_NE(root, nullptr);
    EXPECT_STREQ(root->Attribute("BTCPP_format"), "4");
    const auto model = ReadModel(root);
    int leaves = 0;
    for (const auto* bt = root->FirstChildElement("BehaviorTree"); bt != nullptr;
         bt = bt->NextSiblingElement("BehaviorTree")) {
      CheckNodes(bt->FirstChildElement(), model, factory, t.name, &leaves);
    }
    EXPECT_GT(leaves, 0);
    ++trees;
  }
  EXPECT_EQ(trees, 9);  // obstacle2d and obstacle2d-forbidden for K = 3..6, pivoting
}

}  // namespace
}  // namespace btrl::sim
