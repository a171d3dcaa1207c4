// TreeCompiler: parses BehaviorTree.CPP v4 XML documents (tinyxml2) into a CompiledTree: reads the
// main document, the files it `<include>`s (paths relative to the including file, cycles refused)
// and the documents registered in the Factory; checks the document structure; resolves node IDs
// against the built-ins and the Factory; checks child counts; expands SubTrees (detecting cycles,
// honouring TreeNodesModel `<SubTree>` port defaults); compiles scripts (Script, ScriptCondition,
// Precondition, the _failureIf ... _post attributes) once; and hands each node's port attributes to
// the PortBinder. Every BehaviorTree of the main document (and its includes) is checked, not only
// the one executed. Every error is an InvalidArgument status "source:line: reason"; nothing is
// returned half-built. Internal to btrl_bt.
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
class XMLDocument;
class XMLElement;
}  // namespace tinyxml2

namespace btrl::bt::internal {

// Checks a document the way Factory::RegisterBehaviorTreeFromText does (well-formed, format 4,
// valid tree IDs, includes readable and acyclic) and returns the IDs of the trees it (and its
// includes) define, in document order.
StatusOr<std::vector<std::string>> ListBehaviorTrees(std::string_view xml,
                                                     const std::string& source);

class TreeCompiler {
 public:
  // Limits that keep hostile input from exhausting the stack or memory.
  static constexpr int kMaxDepth = 96;         // nesting of nodes, SubTrees included
  static constexpr int kMaxNodes = 100000;     // nodes after SubTree expansion
  static constexpr int kMaxIncludeDepth = 16;

  TreeCompiler(const Factory& factory, std::string source);
  ~TreeCompiler();

  // `xml` is the main document (may be empty: only the Factory's registered documents), `main_id`
  // the tree to execute ("" : main_tree_to_execute, else the only tree).
  StatusOr<std::unique_ptr<CompiledTree>> Compile(std::string_view xml,
                                                  const std::string& main_id = "");

  // Only reads the documents (for ListBehaviorTrees).
  Status LoadOnly(std::string_view xml, std::vector<std::string>* ids);

 private:
  struct TreeDef {
    const tinyxml2::XMLElement* element;
    int doc;
    bool checked;  // part of the main document or its includes: validated on every compile
  };
  struct ModelPort {
    std::string name;
    std::string default_value;
    bool has_default = false;
    bool learnable = false;  // its description is learn(lo, hi)
    int line = 0;
  };

  // Reads one document (and, recursively, its includes) into docs_ / trees_.
  Status LoadDocument(std::string text, const std::string& source, bool checked, int depth,
                      std::vector<std::string>* include_stack);
  // Expands BehaviorTree `id` as the root of a fresh compilation into out_.
  Status ExpandTree(const std::string& id);
  StatusOr<int32_t> Expand(const tinyxml2::XMLElement* e, int scope, std::string path, int depth);
  StatusOr<int32_t> ExpandSubTree(const tinyxml2::XMLElement* e, const std::vector<XmlAttr>& attrs,
                                  int scope, std::string path, int depth);
  Status ExpandChildren(const tinyxml2::XMLElement* e, int32_t node, int scope, int depth);
  Status CheckLiteralArgs(const CompiledNode& node, int num_children) const;
  // The attributes of a built-in the compiler reads itself (BuiltinNode::raw).
  Status BindRaw(CompiledNode* node, const std::vector<XmlAttr>& raw, int scope);
  // A script attribute of `node`: compiled into out_->scripts, index returned.
  StatusOr<int32_t> AddScript(const CompiledNode& node, std::string_view attr,
                              std::string_view text, int scope);
  // Pre/post-condition attributes (_failureIf, ...) of a node.
  Status BindConditions(CompiledNode* node, const std::vector<XmlAttr>& attrs, int scope);
  // After the main tree is expanded: types the entries only scripts write, converts SetBlackboard
  // literals to their entry's type.
  Status FinishScripts();
  Status Error(int line, const std::string& message) const;

  const Factory& factory_;
  std::unique_ptr<CompiledTree> out_;
  PortBinder binder_;
  std::vector<std::unique_ptr<tinyxml2::XMLDocument>> docs_;
  std::vector<std::string> doc_mains_;  // main_tree_to_execute of each document, or ""
  std::map<std::string, TreeDef, std::less<>> trees_;
  std::vector<std::string> tree_order_;
  std::map<std::string, std::vector<ModelPort>, std::less<>> subtree_models_;
  // Tree ID -> blackboard key -> "learn(lo, hi)" (from the tree's TreeNodesModel model).
  std::map<std::string, std::map<std::string, std::string, std::less<>>, std::less<>> learnable_;
  std::vector<std::string> subtree_stack_;
  // BT.CPP's SubTree instance paths ("" for the tree being expanded): the enclosing ones, and every
  // one seen in this expansion with its line (two equal paths are refused).
  std::vector<std::string> subtree_instances_;
  std::map<std::string, int, std::less<>> subtree_instance_lines_;
  int anonymous_ = 0;
};

}  // namespace btrl::bt::internal
