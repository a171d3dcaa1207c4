#include "core/bt/internal/tree_compiler.h"

#include <tinyxml2.h>

#include <algorithm>

#include "core/bt/internal/builtin_nodes.h"

namespace btrl::bt::internal {
namespace {

using tinyxml2::XMLElement;

bool IsGenericTag(std::string_view tag) {
  return tag == "Action" || tag == "Condition" || tag == "Control" || tag == "Decorator";
}

// BT.CPP's scripted pre/post conditions: silently ignoring one would change what the tree does.
bool IsScriptingAttribute(std::string_view name) {
  static constexpr std::string_view kScripting[] = {"_skipIf",    "_successIf", "_failureIf",
                                                    "_while",     "_onSuccess", "_onFailure",
                                                    "_onHalted",  "_post"};
  return std::find(std::begin(kScripting), std::end(kScripting), name) != std::end(kScripting);
}

int ChildCount(const XMLElement* e) {
  int n = 0;
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) ++n;
  return n;
}

// A node's path segment: its name, else its ID (for a SubTree, the subtree's ID).
std::string Segment(const XMLElement* e) {
  if (const char* name = e->Attribute("name"); name != nullptr && *name != '\0') return name;
  const std::string_view tag = e->Name();
  if (tag == "SubTree" || IsGenericTag(tag)) {
    if (const char* id = e->Attribute("ID"); id != nullptr && *id != '\0') return id;
  }
  return std::string(tag);
}

NodeKind KindOfLeaf(LeafKind kind) {
  switch (kind) {
    case LeafKind::kCondition: return NodeKind::kCondition;
    case LeafKind::kSyncAction: return NodeKind::kSyncAction;
    case LeafKind::kStatefulAction: return NodeKind::kStatefulAction;
  }
  return NodeKind::kSyncAction;
}

// tinyxml2 (>= 9) already rejects duplicated attributes as malformed XML.
std::vector<XmlAttr> ReadAttributes(const XMLElement* e) {
  std::vector<XmlAttr> out;
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a != nullptr; a = a->Next()) {
    out.push_back(XmlAttr{a->Name(), a->Value()});
  }
  return out;
}

std::string Join(const std::vector<std::string>& ids, const char* separator) {
  std::string s;
  for (const std::string& id : ids) s += (s.empty() ? "" : separator) + id;
  return s;
}

}  // namespace

TreeCompiler::TreeCompiler(const Factory& factory, std::string source)
    : factory_(factory), out_(std::make_unique<CompiledTree>()), binder_(out_.get()) {
  out_->source = std::move(source);
}

Status TreeCompiler::Error(int line, const std::string& message) const {
  return InvalidArgumentError(out_->Where(std::max(line, 1)) + message);
}

StatusOr<std::unique_ptr<CompiledTree>> TreeCompiler::Compile(std::string_view xml) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS) {
    const char* what = doc.ErrorStr();
    return Error(doc.ErrorLineNum(), std::string("malformed XML: ") + (what ? what : "unknown"));
  }
  const XMLElement* root = doc.RootElement();
  if (root == nullptr) return Error(1, "malformed XML: no document element");
  BTRL_RETURN_IF_ERROR(CollectTrees(root));
  // Check every tree on its own first, so an error in a tree that is not executed is still
  // reported; then build the executed one.
  for (const std::string& id : tree_order_) {
    if (id != out_->main_tree) BTRL_RETURN_IF_ERROR(ExpandTree(id));
  }
  BTRL_RETURN_IF_ERROR(ExpandTree(out_->main_tree));
  binder_.Finish();
  return std::move(out_);
}

Status TreeCompiler::CollectTrees(const XMLElement* root) {
  if (std::string_view(root->Name()) != "root") {
    return Error(root->GetLineNum(), std::string("the document element must be <root>, got <") +
                                         root->Name() + ">");
  }
  if (const char* format = root->Attribute("BTCPP_format");
      format != nullptr && std::string_view(format) != "4") {
    return Error(root->GetLineNum(), std::string("unsupported BTCPP_format=\"") + format +
                                         "\": btrl reads BehaviorTree.CPP v4 XML "
                                         "(BTCPP_format=\"4\")");
  }
  for (const XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string_view tag = e->Name();
    if (tag == "TreeNodesModel") continue;
    if (tag == "include") {
      return Error(e->GetLineNum(), "<include> is not supported: put every tree in one file");
    }
    if (tag != "BehaviorTree") {
      return Error(e->GetLineNum(), "unexpected <" + std::string(tag) +
                                        "> under <root>: expected <BehaviorTree> or "
                                        "<TreeNodesModel>");
    }
    const char* id = e->Attribute("ID");
    if (id == nullptr || *id == '\0') {
      return Error(e->GetLineNum(), "<BehaviorTree> needs an ID attribute");
    }
    if (!trees_.emplace(id, e).second) {
      return Error(e->GetLineNum(), std::string("BehaviorTree ID \"") + id + "\" is defined twice");
    }
    tree_order_.push_back(id);
    if (const int n = ChildCount(e); n != 1) {
      return Error(e->GetLineNum(), std::string("BehaviorTree \"") + id +
                                        "\" must have exactly one root node, has " +
                                        std::to_string(n));
    }
  }
  if (trees_.empty()) return Error(root->GetLineNum(), "no <BehaviorTree> in the document");
  if (const char* main = root->Attribute("main_tree_to_execute"); main != nullptr) {
    if (trees_.count(main) == 0) {
      return Error(root->GetLineNum(), std::string("main_tree_to_execute=\"") + main +
                                           "\" names no BehaviorTree (defined: " +
                                           Join(tree_order_, ", ") + ")");
    }
    out_->main_tree = main;
  } else if (trees_.size() == 1) {
    out_->main_tree = tree_order_.front();
  } else {
    return Error(root->GetLineNum(), "the document defines " + std::to_string(trees_.size()) +
                                         " BehaviorTrees (" + Join(tree_order_, ", ") +
                                         ") but no main_tree_to_execute");
  }
  return Status::Ok();
}

Status TreeCompiler::ExpandTree(const std::string& id) {
  out_->nodes.clear();
  binder_.Reset();
  subtree_stack_.assign(1, id);
  const XMLElement* top = trees_.at(id)->FirstChildElement();
  BTRL_ASSIGN_OR_RETURN(int32_t root, Expand(top, PortBinder::kRootScope, id + "/" + Segment(top), 0));
  BTRL_CHECK_EQ(root, 0);
  return Status::Ok();
}

StatusOr<int32_t> TreeCompiler::Expand(const XMLElement* e, int scope, std::string path,
                                       int depth) {
  const int line = e->GetLineNum();
  if (depth >= kMaxDepth) {
    return Error(line, "the tree is nested deeper than " + std::to_string(kMaxDepth) +
                           " levels (SubTrees included)");
  }
  if (out_->nodes.size() >= static_cast<size_t>(kMaxNodes)) {
    return Error(line, "the tree has more than " + std::to_string(kMaxNodes) +
                           " nodes after SubTree expansion");
  }
  const std::vector<XmlAttr> attrs = ReadAttributes(e);
  const std::string_view tag = e->Name();
  if (tag == "SubTree") return ExpandSubTree(e, attrs, scope, std::move(path), depth);

  const bool generic = IsGenericTag(tag);
  std::string_view id = tag;
  if (generic) {
    const char* attr_id = e->Attribute("ID");
    if (attr_id == nullptr || *attr_id == '\0') {
      return Error(line, "<" + std::string(tag) + "> needs an ID attribute");
    }
    id = attr_id;
  }
  const BuiltinNode* builtin = FindBuiltin(id);
  std::shared_ptr<const NodeManifest> manifest = builtin ? nullptr : factory_.Find(id);
  if (builtin == nullptr && manifest == nullptr) {
    if (trees_.count(id) != 0) {
      return Error(line, "\"" + std::string(id) + "\" is a BehaviorTree: include it with <SubTree ID=\"" +
                             std::string(id) + "\"/>");
    }
    return Error(line, "unknown node ID \"" + std::string(id) +
                           "\": not a built-in node and not registered in the factory");
  }
  const NodeKind kind = builtin ? builtin->kind : KindOfLeaf(manifest->kind);
  const NodeCategory category = CategoryOf(kind);
  if (generic && tag != CategoryName(category)) {
    return Error(line, "<" + std::string(tag) + " ID=\"" + std::string(id) + "\">: " +
                           std::string(id) + " is " + CategoryWithArticle(category) + " node");
  }
  const int children = ChildCount(e);
  const std::string id_str(id);
  if ((category == NodeCategory::kAction || category == NodeCategory::kCondition) && children != 0) {
    return Error(line, "leaf node " + id_str + " must not have children, has " +
                           std::to_string(children));
  }
  if (category == NodeCategory::kDecorator && children != 1) {
    return Error(line, "decorator " + id_str + " must have exactly one child, has " +
                           std::to_string(children));
  }
  if (category == NodeCategory::kControl && children == 0) {
    return Error(line, "control node " + id_str + " must have at least one child");
  }

  const int32_t index = static_cast<int32_t>(out_->nodes.size());
  out_->nodes.emplace_back();
  CompiledNode& node = out_->nodes.back();
  node.kind = kind;
  node.id = id_str;
  node.name = id_str;
  node.path = std::move(path);
  node.line = line;
  node.ports = builtin ? &builtin->ports : &manifest->ports;
  node.manifest = std::move(manifest);

  std::vector<XmlAttr> port_attrs;
  for (const XmlAttr& a : attrs) {
    if (a.name == "name") {
      if (!a.value.empty()) node.name = std::string(a.value);
    } else if (a.name == "ID") {
      if (!generic && a.value != tag) {
        return Error(line, "ID=\"" + std::string(a.value) + "\" contradicts the tag <" +
                               std::string(tag) + ">");
      }
    } else if (a.name.front() == '_') {
      if (IsScriptingAttribute(a.name)) {
        return Error(line, "attribute '" + std::string(a.name) +
                               "': BT.CPP scripted pre/post conditions are not supported");
      }
    } else {
      port_attrs.push_back(a);
    }
  }
  BTRL_RETURN_IF_ERROR(binder_.BindNode(&node, port_attrs, scope));
  BTRL_RETURN_IF_ERROR(CheckLiteralArgs(node, children));
  BTRL_RETURN_IF_ERROR(ExpandChildren(e, index, scope, depth));
  return index;
}

Status TreeCompiler::CheckLiteralArgs(const CompiledNode& node, int num_children) const {
  if (node.manifest != nullptr || node.bindings.empty()) return Status::Ok();
  int args[2] = {0, 0};
  for (size_t k = 0; k < node.bindings.size() && k < 2; ++k) {
    const PortBinding& b = node.bindings[k];
    // Blackboard values are checked when the node reads them.
    if (b.kind != PortBinding::Kind::kLiteral) return Status::Ok();
    args[k] = std::get<int>(out_->literals[b.index]);
  }
  const Status s = CheckBuiltinArgs(node.kind, args[0], args[1], num_children);
  if (!s.ok()) return Error(node.line, node.id + ": " + s.message());
  return Status::Ok();
}

StatusOr<int32_t> TreeCompiler::ExpandSubTree(const XMLElement* e,
                                              const std::vector<XmlAttr>& attrs, int scope,
                                              std::string path, int depth) {
  const int line = e->GetLineNum();
  if (const int n = ChildCount(e); n != 0) {
    return Error(line, "<SubTree> must not have children, has " + std::to_string(n));
  }
  const char* id = e->Attribute("ID");
  if (id == nullptr || *id == '\0') {
    return Error(line, "<SubTree> needs an ID attribute naming a BehaviorTree");
  }
  auto tree = trees_.find(id);
  if (tree == trees_.end()) {
    return Error(line, std::string("unknown SubTree ID \"") + id + "\" (this file defines: " +
                           Join(tree_order_, ", ") + ")");
  }
  if (std::find(subtree_stack_.begin(), subtree_stack_.end(), id) != subtree_stack_.end()) {
    return Error(line, "SubTree cycle: " + Join(subtree_stack_, " -> ") + " -> " + id +
                           " (a tree may not include itself, directly or indirectly)");
  }
  bool autoremap = false;
  for (const XmlAttr& a : attrs) {
    if (a.name != "_autoremap") continue;
    auto v = ParsePortValue(PortType::kBool, a.value);
    if (!v.ok()) return Error(line, "_autoremap: " + v.status().message());
    autoremap = std::get<bool>(*v);
  }
  const int sub_scope = binder_.NewScope(scope, autoremap);
  std::string name = id;
  for (const XmlAttr& a : attrs) {
    if (a.name == "ID") continue;
    if (a.name == "name") {
      if (!a.value.empty()) name = std::string(a.value);
    } else if (a.name.front() == '_') {
      if (IsScriptingAttribute(a.name)) {
        return Error(line, "attribute '" + std::string(a.name) +
                               "': BT.CPP scripted pre/post conditions are not supported");
      }
    } else {
      BTRL_RETURN_IF_ERROR(binder_.AddRemap(sub_scope, a, line));
    }
  }

  const int32_t index = static_cast<int32_t>(out_->nodes.size());
  out_->nodes.emplace_back();
  {
    CompiledNode& node = out_->nodes.back();
    node.kind = NodeKind::kSubTree;
    node.id = "SubTree";
    node.name = std::move(name);
    node.path = path;
    node.line = line;
    node.ports = &NoPorts();
  }
  const XMLElement* top = tree->second->FirstChildElement();
  subtree_stack_.push_back(id);
  auto child = Expand(top, sub_scope, path + "/" + Segment(top), depth + 1);
  subtree_stack_.pop_back();
  if (!child.ok()) return child.status();
  out_->nodes[index].children.push_back(*child);
  return index;
}

Status TreeCompiler::ExpandChildren(const XMLElement* e, int32_t node, int scope, int depth) {
  // Siblings with the same segment are told apart by their 1-based rank: "MoveRelative[2]".
  std::vector<std::string> segments;
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) {
    segments.push_back(Segment(c));
  }
  std::map<std::string, int> total;
  for (const std::string& s : segments) ++total[s];
  std::map<std::string, int> rank;
  const std::string parent_path = out_->nodes[node].path;
  size_t i = 0;
  for (const XMLElement* c = e->FirstChildElement(); c != nullptr;
       c = c->NextSiblingElement(), ++i) {
    std::string path = parent_path + "/" + segments[i];
    if (total[segments[i]] > 1) {
      path += '[';
      path += std::to_string(++rank[segments[i]]);
      path += ']';
    }
    BTRL_ASSIGN_OR_RETURN(int32_t child, Expand(c, scope, std::move(path), depth + 1));
    out_->nodes[node].children.push_back(child);
  }
  return Status::Ok();
}

}  // namespace btrl::bt::internal
