// Tree: an immutable behavior tree parsed from BehaviorTree.CPP v4 XML, with SubTrees expanded,
// every port bound and literal values converted at load time, and the ParameterSpace of its
// learnable parameters. Episodes share one Tree (std::shared_ptr<const Tree>) and each gets its own
// TreeInstance from Instantiate().
//
//   BTRL_ASSIGN_OR_RETURN(auto tree, Tree::FromFile("deploy/trees/obstacle2d_k3.xml", factory));
//   BTRL_ASSIGN_OR_RETURN(auto episode, tree->Instantiate({.host = &world, .params = &policy}));
//   while (episode->Tick() == NodeStatus::kRunning) world.Step();
//
// Loading fails with InvalidArgument "file:line: reason" on malformed XML, a BTCPP_format other
// than 4, an unknown node ID, a wrong number of children, an unknown attribute, a missing required
// port, a value that does not convert to the port's type, conflicting types on a blackboard entry,
// a malformed or misplaced learn(lo, hi), an unknown SubTree ID or a cycle of SubTrees; nothing is
// returned half-built, and no exception escapes.
//
// Learnable ports are written `dx="learn(-0.5, 0.5)"` (btrl's shorthand), or in a form stock
// BehaviorTree.CPP loads with typed ports: `dx="{theta_1_dx}"`, with the entry declared learnable
// in the tree's TreeNodesModel model,
//   <SubTree ID="MainTree"><input_port name="theta_1_dx" type="double">learn(-0.5, 0.5)</input_port>
// which btrl rewrites to learn(-0.5, 0.5) on every port of that tree that reads the entry (the
// parameter space is the same: the component is named after the port, "1.dx"). In BT.CPP the
// entry is an ordinary blackboard entry that a policy node (or `btrl export`) fills in.
//
// Thread safety: immutable; parameter_space() and Instantiate() may be called from many threads.
// The Tree keeps what it needs from the Factory, which may be destroyed after loading.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include "core/bt/factory.h"
#include "core/bt/parameter_space.h"
#include "core/bt/tree_instance.h"
#include "core/common/status.h"

namespace btrl::bt {

namespace internal {
struct CompiledTree;
}  // namespace internal

class Tree : public std::enable_shared_from_this<Tree> {
 public:
  // NotFound when the file cannot be read; otherwise as FromText with the path as source name.
  static StatusOr<std::shared_ptr<const Tree>> FromFile(const std::string& path, const Factory& f);
  // `source_name` prefixes error messages ("<source_name>:<line>: ...") and is the directory
  // relative <include path="..."> resolve against. `tree_id` picks the BehaviorTree to execute;
  // "" means the document's main_tree_to_execute, else its only tree. Trees registered in the
  // factory (RegisterBehaviorTreeFromText) may be used as SubTrees.
  static StatusOr<std::shared_ptr<const Tree>> FromText(std::string_view xml, const Factory& f,
                                                        std::string source_name = "<string>",
                                                        const std::string& tree_id = "");
  static StatusOr<std::shared_ptr<const Tree>> FromFile(const std::string& path, const Factory& f,
                                                        const std::string& tree_id);
  // BT.CPP's factory.createTree(id): the tree `tree_id` of the documents registered in `f`.
  static StatusOr<std::shared_ptr<const Tree>> Create(const Factory& f, const std::string& tree_id);

  ~Tree();
  Tree(const Tree&) = delete;
  Tree& operator=(const Tree&) = delete;

  const ParameterSpace& parameter_space() const;

  // A fresh instance: builds every leaf node (calling its constructor). Fails with
  // InvalidArgument "file:line: ..." when a node needs a host of a type the options do not
  // provide, asks NodeInit for a port it did not declare, or its constructor throws.
  StatusOr<std::unique_ptr<TreeInstance>> Instantiate(const InstanceOptions& opts = {}) const;

  const std::string& source_name() const;
  const std::string& main_tree_id() const;
  // Nodes after SubTree expansion, SubTree wrappers included.
  int node_count() const;

  // Node `index` (0..node_count()-1) of the expanded tree, in pre-order; its StatusChange uid is
  // index + 1. The references live as long as the Tree.
  struct NodeInfo {
    const std::string& id;    // "Sequence", "MoveRelative", "SubTree"
    const std::string& name;  // the XML name, else the ID (a SubTree: else its tree's ID)
    const std::string& path;  // unique path in the expanded tree
    int line;
    const char* category;     // "Action", "Condition", "Control", "Decorator" (a SubTree)
  };
  NodeInfo node(int index) const;

  // The parsed form, for btrl_bt's own modules (loggers, export).
  const internal::CompiledTree& compiled() const { return *compiled_; }

 private:
  friend class internal::Executor;

  explicit Tree(std::unique_ptr<const internal::CompiledTree> compiled);

  std::unique_ptr<const internal::CompiledTree> compiled_;
};

}  // namespace btrl::bt
