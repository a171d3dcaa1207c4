// TreeCompiler: parses a BehaviorTree.CPP v4 XML document (tinyxml2) into a CompiledTree: checks
// the document structure, resolves node IDs against the built-ins and the Factory, checks child
// counts, expands SubTrees (detecting cycles) and hands each node's port attributes to the
// PortBinder. Every BehaviorTree in the file is checked, not only the one executed. Every error is
// an InvalidArgument status "source:line: reason"; nothing is returned half-built. Internal to
// btrl_bt.
//
// Thread safety: none; one compiler per call. The Factory is only read.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "core/bt/factory.h"
#include "core/bt/internal/compiled_tree.h"
#include "core/bt/internal/port_binder.h"
#include "core/common/status.h"

namespace tinyxml2 {
class XMLElement;
}  // namespace tinyxml2

namespace btrl::bt::internal {

class TreeCompiler {
 public:
  // Limits that keep hostile input from exhausting the stack or memory.
  static constexpr int kMaxDepth = 96;         // nesting of nodes, SubTrees included
  static constexpr int kMaxNodes = 100000;     // nodes after SubTree expansion

  TreeCompiler(const Factory& factory, std::string source);

  StatusOr<std::unique_ptr<CompiledTree>> Compile(std::string_view xml);

 private:
  Status CollectTrees(const tinyxml2::XMLElement* root);
  // Expands BehaviorTree `id` as the root of a fresh compilation into out_.
  Status ExpandTree(const std::string& id);
  StatusOr<int32_t> Expand(const tinyxml2::XMLElement* e, int scope, std::string path, int depth);
  StatusOr<int32_t> ExpandSubTree(const tinyxml2::XMLElement* e, const std::vector<XmlAttr>& attrs,
                                  int scope, std::string path, int depth);
  Status ExpandChildren(const tinyxml2::XMLElement* e, int32_t node, int scope, int depth);
  Status CheckLiteralArgs(const CompiledNode& node, int num_children) const;
  Status Error(int line, const std::string& message) const;

  const Factory& factory_;
  std::unique_ptr<CompiledTree> out_;
  PortBinder binder_;
  std::map<std::string, const tinyxml2::XMLElement*, std::less<>> trees_;
  std::vector<std::string> tree_order_;
  std::vector<std::string> subtree_stack_;
};

}  // namespace btrl::bt::internal
