#include "core/bt/internal/tree_compiler.h"

#include <tinyxml2.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/text.h"

namespace btrl::bt::internal {
namespace {

using tinyxml2::XMLElement;

bool IsGenericTag(std::string_view tag) {
  return tag == "Action" || tag == "Condition" || tag == "Control" || tag == "Decorator";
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
    case LeafKind::kControl: return NodeKind::kUserControl;
    case LeafKind::kDecorator: return NodeKind::kUserDecorator;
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

// BT.CPP (4.8.4 and later) names: no blank or control character and none of < > & " ' / \ : * ?
// | . (a tree or node ID must also be non-empty and not "Root"/"root").
bool HasForbiddenNameChar(std::string_view name) {
  for (char ch : name) {
    const auto c = static_cast<unsigned char>(ch);
    if (c <= 0x20 || c == 0x7f) return true;
    if (std::string_view("<>&\"'/\\:*?|.").find(ch) != std::string_view::npos) return true;
  }
  return false;
}

bool IsValidTreeId(std::string_view id) { return !id.empty() && !HasForbiddenNameChar(id); }

// A port of a TreeNodesModel <SubTree> model, as BT.CPP validates it: a valid name, not starting
// with a digit, and not one of the attributes the SubTree element itself reads.
bool IsValidModelPortName(std::string_view name) {
  static constexpr std::string_view kReserved[] = {
      "name",      "ID",     "_autoremap", "_failureIf", "_successIf", "_skipIf",
      "_while",    "_onHalted", "_onFailure", "_onSuccess", "_post"};
  if (name.empty() || HasForbiddenNameChar(name) || (name.front() >= '0' && name.front() <= '9')) {
    return false;
  }
  return std::find(std::begin(kReserved), std::end(kReserved), name) == std::end(kReserved);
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

TreeCompiler::~TreeCompiler() = default;

Status TreeCompiler::Error(int line, const std::string& message) const {
  return InvalidArgumentError(out_->Where(std::max(line, 1)) + message);
}

StatusOr<std::vector<std::string>> ListBehaviorTrees(std::string_view xml,
                                                     const std::string& source) {
  Factory none;
  TreeCompiler compiler(none, source);
  std::vector<std::string> ids;
  BTRL_RETURN_IF_ERROR(compiler.LoadOnly(xml, &ids));
  return ids;
}

Status TreeCompiler::LoadOnly(std::string_view xml, std::vector<std::string>* ids) {
  std::vector<std::string> stack;
  BTRL_RETURN_IF_ERROR(LoadDocument(std::string(xml), out_->source, true, 0, &stack));
  *ids = tree_order_;
  return Status::Ok();
}

StatusOr<std::unique_ptr<CompiledTree>> TreeCompiler::Compile(std::string_view xml,
                                                              const std::string& main_id) {
  std::vector<std::string> stack;
  out_->enums = factory_.scripting_enums();
  const bool has_main_doc = !xml.empty() || factory_.documents().empty();
  if (has_main_doc) {
    BTRL_RETURN_IF_ERROR(LoadDocument(std::string(xml), out_->source, true, 0, &stack));
  }
  const size_t own_trees = tree_order_.size();
  // Trees registered in the factory are available as SubTrees (and by ID); the main document's
  // own trees win no tie: a duplicated ID is an error, as in BT.CPP.
  for (const auto& d : factory_.documents()) {
    stack.clear();
    BTRL_RETURN_IF_ERROR(LoadDocument(d->text, d->source, false, 0, &stack));
  }
  out_->compile_doc = 0;
  std::string main = main_id;
  if (main.empty() && has_main_doc) main = doc_mains_.front();
  if (main.empty()) {
    if (own_trees == 1) {
      main = tree_order_.front();
    } else if (!has_main_doc && tree_order_.size() == 1) {
      main = tree_order_.front();
    } else {
      std::vector<std::string> own(tree_order_.begin(),
                                   tree_order_.begin() + (has_main_doc ? own_trees : tree_order_.size()));
      return Error(1, "the document defines " + std::to_string(own.size()) +
                          " BehaviorTrees (" + Join(own, ", ") +
                          ") but no main_tree_to_execute: set it, or name the tree to create");
    }
  }
  if (trees_.count(main) == 0) {
    return Error(1, "no BehaviorTree \"" + main + "\" (defined: " + Join(tree_order_, ", ") + ")");
  }
  out_->main_tree = main;
  // Check every tree of the main document on its own first, so an error in a tree that is not
  // executed is still reported; then build the executed one.
  for (const std::string& id : tree_order_) {
    if (id != out_->main_tree && trees_.at(id).checked) BTRL_RETURN_IF_ERROR(ExpandTree(id));
  }
  BTRL_RETURN_IF_ERROR(ExpandTree(out_->main_tree));
  BTRL_RETURN_IF_ERROR(FinishScripts());
  binder_.Finish();
  for (size_t i = 0; i < out_->nodes.size(); ++i) {
    CompiledNode& n = out_->nodes[i];
    if (n.kind != NodeKind::kSetBlackboard || n.slots[1] >= 0) continue;
    const SlotDef& target = out_->slots[n.slots[0]];
    const ValueType target_type{target.type, target.custom};
    auto v = ParsePortValue(target_type, n.texts[1], &out_->enums);
    if (!v.ok()) {
      return InvalidArgumentError(out_->Where(n) + "SetBlackboard value \"" + n.texts[1] +
                                  "\" for entry '" + target.key + "' (" +
                                  target_type.name() + "): " + v.status().message());
    }
    n.values.assign(1, std::move(v).value());
  }
  out_->compile_doc = 0;
  return std::move(out_);
}

Status TreeCompiler::LoadDocument(std::string text, const std::string& source, bool checked,
                                  int depth, std::vector<std::string>* include_stack) {
  const int doc_index = static_cast<int>(out_->sources.size());
  if (doc_index >= 1000) return InvalidArgumentError(source + ": too many documents");
  out_->sources.push_back(source);
  out_->compile_doc = doc_index;
  auto doc = std::make_unique<tinyxml2::XMLDocument>();
  if (doc->Parse(text.data(), text.size()) != tinyxml2::XML_SUCCESS) {
    const char* what = doc->ErrorStr();
    return Error(doc->ErrorLineNum(), std::string("malformed XML: ") + (what ? what : "unknown"));
  }
  const XMLElement* root = doc->RootElement();
  docs_.push_back(std::move(doc));
  doc_mains_.emplace_back();
  if (root == nullptr) return Error(1, "malformed XML: no document element");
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
  if (const char* main = root->Attribute("main_tree_to_execute"); main != nullptr) {
    doc_mains_[doc_index] = main;
  }
  std::vector<std::string> defined;
  int models_line = 0;  // line of the document's <TreeNodesModel>, 0: none yet
  // BT.CPP's VerifyXML requires an ID on a <BehaviorTree> that is not alone in its document.
  // (BT.CPP counts every child of <root>; btrl lets a <TreeNodesModel> sit beside an anonymous
  // tree, since it defines no tree.)
  int tree_siblings = 0;
  for (const XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const std::string_view tag = e->Name();
    if (tag == "BehaviorTree" || tag == "include") ++tree_siblings;
  }
  for (const XMLElement* e = root->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    out_->compile_doc = doc_index;
    const std::string_view tag = e->Name();
    if (tag == "TreeNodesModel") {
      // BT.CPP's VerifyXML: "Only a single node <TreeNodesModel> is supported".
      if (models_line != 0) {
        return Error(e->GetLineNum(), "a second <TreeNodesModel> (the first is at line " +
                                          std::to_string(models_line) +
                                          "): a document may have only one, as in BT.CPP");
      }
      models_line = e->GetLineNum();
      for (const XMLElement* m = e->FirstChildElement(); m != nullptr; m = m->NextSiblingElement()) {
        if (std::string_view(m->Name()) != "SubTree") continue;
        const char* id = m->Attribute("ID");
        if (id == nullptr || *id == '\0') {
          return Error(m->GetLineNum(), "<SubTree> in <TreeNodesModel> needs an ID attribute "
                                        "naming the tree it models");
        }
        std::vector<ModelPort> ports;
        for (const XMLElement* p = m->FirstChildElement(); p != nullptr; p = p->NextSiblingElement()) {
          const std::string_view port_tag = p->Name();
          if (port_tag != "input_port" && port_tag != "output_port" && port_tag != "inout_port") {
            continue;  // Groot2's <MetadataFields> and the like
          }
          const char* name = p->Attribute("name");
          if (name == nullptr) {
            return Error(p->GetLineNum(), "<" + std::string(port_tag) + "> of the SubTree model \"" +
                                              id + "\" needs a name attribute");
          }
          if (!IsValidModelPortName(name)) {
            return Error(p->GetLineNum(),
                         "<" + std::string(port_tag) + " name=\"" + name + "\"> of the SubTree model \"" +
                             id + "\": not a valid port name (no blanks or < > & \" ' / \\ : * ? | ., "
                             "not starting with a digit, not name, ID or an _attribute)");
          }
          for (const ModelPort& q : ports) {
            if (q.name == name) {
              return Error(p->GetLineNum(), "port \"" + std::string(name) +
                                                "\" is declared twice in the SubTree model \"" + id +
                                                "\" (also at line " + std::to_string(q.line) +
                                                "): which declaration holds is ambiguous");
            }
          }
          ModelPort port;
          port.name = name;
          port.line = p->GetLineNum();
          if (const char* d = p->Attribute("default"); d != nullptr) {
            port.default_value = d;
            port.has_default = true;
          }
          // A learnable blackboard entry: its description is learn(lo, hi) (btrl's BT.CPP-
          // loadable form of learnable ports; see tree.h).
          if (const char* text = p->GetText(); text != nullptr) {
            const std::string_view t = Trim(text);
            if (t.substr(0, 6) == "learn(") {
              learnable_[id][name] = std::string(t);
              port.learnable = true;
            }
          }
          ports.push_back(std::move(port));
        }
        subtree_models_[id] = std::move(ports);
      }
      continue;
    }
    if (tag == "include") {
      if (e->Attribute("ros_pkg") != nullptr) {
        return Error(e->GetLineNum(), "<include ros_pkg=...> needs ROS; btrl resolves only "
                                      "paths (relative to the including file)");
      }
      const char* path = e->Attribute("path");
      if (path == nullptr || *path == '\0') {
        return Error(e->GetLineNum(), "<include> needs a path attribute");
      }
      std::filesystem::path p(path);
      if (p.is_relative()) {
        const std::filesystem::path base = std::filesystem::path(source).parent_path();
        p = base / p;
      }
      std::error_code ec;
      std::filesystem::path canonical = std::filesystem::weakly_canonical(p, ec);
      if (ec) canonical = p.lexically_normal();
      const std::string key = canonical.string();
      if (std::find(include_stack->begin(), include_stack->end(), key) != include_stack->end() ||
          key == std::filesystem::weakly_canonical(source, ec).string()) {
        return Error(e->GetLineNum(), "<include path=\"" + std::string(path) +
                                          "\"> includes itself, directly or indirectly (" +
                                          Join(*include_stack, " -> ") + ")");
      }
      if (depth >= kMaxIncludeDepth) return Error(e->GetLineNum(), "includes nested too deeply");
      std::ifstream in(p, std::ios::binary);
      if (!in) {
        return Error(e->GetLineNum(), "<include path=\"" + std::string(path) +
                                          "\">: cannot open " + p.string());
      }
      std::ostringstream content;
      content << in.rdbuf();
      include_stack->push_back(key);
      BTRL_RETURN_IF_ERROR(LoadDocument(content.str(), p.string(), checked, depth + 1,
                                        include_stack));
      include_stack->pop_back();
      continue;
    }
    if (tag != "BehaviorTree") {
      return Error(e->GetLineNum(), "unexpected <" + std::string(tag) +
                                        "> under <root>: expected <BehaviorTree>, <include> or "
                                        "<TreeNodesModel>");
    }
    std::string id;
    if (const char* a = e->Attribute("ID"); a != nullptr) {
      id = a;
      if (id.empty()) return Error(e->GetLineNum(), "<BehaviorTree ID=\"\">: the ID is empty");
      if (!IsValidTreeId(id)) {
        return Error(e->GetLineNum(), "BehaviorTree ID \"" + id +
                                          "\" is malformed: BT.CPP tree IDs contain no blank, "
                                          "control character or any of < > & \" ' / \\ : * ? | .");
      }
      if (IsReservedId(id) || id == "Root") {
        return Error(e->GetLineNum(), "BehaviorTree ID \"" + id +
                                          "\" is reserved (a built-in node or an XML keyword)");
      }
      if (factory_.Find(id) != nullptr) {
        return Error(e->GetLineNum(), "BehaviorTree ID \"" + id +
                                          "\" is the ID of a registered node: BT.CPP refuses a tree "
                                          "named like a node type");
      }
    } else {
      if (tree_siblings > 1) {
        return Error(e->GetLineNum(), "this <BehaviorTree> needs an ID attribute: the document "
                                      "has other trees or includes (BT.CPP names only a lone "
                                      "tree for you)");
      }
      // BT.CPP names an anonymous tree "BehaviorTree_<n>"; alone in its document it is the main one.
      id = "BehaviorTree_" + std::to_string(anonymous_++);
    }
    if (trees_.count(id) != 0) {
      const TreeDef& first = trees_.at(id);
      return Error(e->GetLineNum(), "BehaviorTree ID \"" + id + "\" is defined twice (also in " +
                                        out_->sources[first.doc] + ":" +
                                        std::to_string(first.element->GetLineNum()) + ")");
    }
    if (const int n = ChildCount(e); n != 1) {
      return Error(e->GetLineNum(), "BehaviorTree \"" + id +
                                        "\" must have exactly one root node, has " +
                                        std::to_string(n));
    }
    trees_.emplace(id, TreeDef{e, doc_index, checked});
    tree_order_.push_back(id);
    defined.push_back(id);
  }
  out_->compile_doc = doc_index;
  if (depth == 0 && tree_order_.empty()) {
    return Error(root->GetLineNum(), "no <BehaviorTree> in the document");
  }
  if (!doc_mains_[doc_index].empty() && depth == 0 && checked &&
      trees_.count(doc_mains_[doc_index]) == 0) {
    return Error(root->GetLineNum(), "main_tree_to_execute=\"" + doc_mains_[doc_index] +
                                         "\" names no BehaviorTree (defined: " +
                                         Join(tree_order_, ", ") + ")");
  }
  // A single anonymous tree is its document's main tree.
  if (doc_mains_[doc_index].empty() && defined.size() == 1) doc_mains_[doc_index] = defined[0];
  return Status::Ok();
}

Status TreeCompiler::ExpandTree(const std::string& id) {
  out_->nodes.clear();
  out_->scripts.clear();
  out_->conditions.clear();
  binder_.Reset();
  subtree_stack_.assign(1, id);
  subtree_instances_.assign(1, std::string());
  subtree_instance_lines_.clear();
  const TreeDef& def = trees_.at(id);
  out_->compile_doc = def.doc;
  const XMLElement* top = def.element->FirstChildElement();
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
  if (builtin != nullptr && builtin->min_children >= 0 &&
      (children < builtin->min_children ||
       (builtin->max_children >= 0 && children > builtin->max_children))) {
    const std::string want =
        builtin->max_children == builtin->min_children
            ? "exactly " + std::to_string(builtin->min_children)
            : builtin->max_children < 0
                  ? "at least " + std::to_string(builtin->min_children)
                  : std::to_string(builtin->min_children) + " or " +
                        std::to_string(builtin->max_children);
    return Error(line, id_str + " must have " + want + " children, has " +
                           std::to_string(children));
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

  node.doc = static_cast<int16_t>(out_->compile_doc);

  std::vector<XmlAttr> port_attrs;
  std::vector<XmlAttr> raw_attrs;
  for (const XmlAttr& a : attrs) {
    if (a.name == "name") {
      if (!a.value.empty()) node.name = std::string(a.value);
    } else if (a.name == "ID") {
      // BT.CPP: "Attribute [ID] is not allowed in <Sequence>" (only the generic tags take one).
      if (!generic) {
        return Error(line, "<" + std::string(tag) + " ID=\"" + std::string(a.value) +
                               "\">: the ID attribute is allowed only on <Action>, <Condition>, "
                               "<Control>, <Decorator> and <SubTree>");
      }
    } else if (a.name.front() == '_') {
      // _description, _uid, _fullpath (Groot), and the scripted conditions (below).
    } else if (builtin != nullptr &&
               std::find(builtin->raw.begin(), builtin->raw.end(), a.name) != builtin->raw.end()) {
      raw_attrs.push_back(a);
    } else {
      port_attrs.push_back(a);
    }
  }
  // A port reading a learnable entry of this tree ({theta_1_dx} declared learn(lo, hi) in the
  // tree's TreeNodesModel <SubTree> model) is bound as if learn(lo, hi) were written on it.
  if (auto l = learnable_.find(subtree_stack_.back()); l != learnable_.end()) {
    for (XmlAttr& a : port_attrs) {
      std::string key;
      bool root = false;
      if (!ParseBlackboardRef(a.value, &key, &root) || root) continue;
      if (auto bounds = l->second.find(key); bounds != l->second.end()) a.value = bounds->second;
    }
  }
  BTRL_RETURN_IF_ERROR(binder_.BindNode(&node, port_attrs, scope));
  BTRL_RETURN_IF_ERROR(CheckLiteralArgs(node, children));
  if (builtin != nullptr && !builtin->raw.empty()) {
    BTRL_RETURN_IF_ERROR(BindRaw(&out_->nodes[index], raw_attrs, scope));
  }
  BTRL_RETURN_IF_ERROR(BindConditions(&out_->nodes[index], attrs, scope));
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
    return Error(line, std::string("unknown SubTree ID \"") + id + "\" (defined: " +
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
      // _autoremap (above), the scripted conditions (below), Groot's _description / _uid.
    } else {
      BTRL_RETURN_IF_ERROR(binder_.AddRemap(sub_scope, a, line));
    }
  }
  // TreeNodesModel <SubTree> port defaults, for the ports this SubTree element does not remap.
  // A model port without a default must be remapped (unless _autoremap), as BT.CPP requires;
  // a learnable entry is exempt: btrl's policy writes it.
  if (auto model = subtree_models_.find(id); model != subtree_models_.end()) {
    for (const ModelPort& p : model->second) {
      bool given = false;
      for (const XmlAttr& a : attrs) given = given || a.name == p.name;
      if (given) continue;
      if (p.has_default) {
        BTRL_RETURN_IF_ERROR(binder_.AddRemap(sub_scope, XmlAttr{p.name, p.default_value}, line));
      } else if (!autoremap && !p.learnable) {
        return Error(line, "<SubTree ID=\"" + std::string(id) + "\"> does not remap port '" +
                               p.name + "', which the tree's <TreeNodesModel> model declares "
                               "without a default (remap it, give it a default, or set "
                               "_autoremap=\"true\")");
      }
    }
  }
  // BT.CPP names each SubTree instance by its parent instance and its name attribute (else
  // ID::uid) and refuses two instances with the same path ("Duplicate SubTree path detected"):
  // two SubTrees of one tree may not share a name, even under different parents.
  std::string instance = subtree_instances_.back().empty() ? "" : subtree_instances_.back() + "/";
  if (const char* given_name = e->Attribute("name"); given_name != nullptr) {
    instance += given_name;
    if (instance.empty() || subtree_instance_lines_.count(instance) != 0) {
      const int first = instance.empty() ? 0 : subtree_instance_lines_.at(instance);
      return Error(line, "two SubTree instances named \"" + std::string(given_name) + "\" in tree \"" +
                             subtree_stack_.back() + "\"" +
                             (first > 0 ? " (the other at line " + std::to_string(first) + ")" : "") +
                             ": give each SubTree a different name, or none (BT.CPP refuses "
                             "duplicate SubTree paths)");
    }
  } else {
    instance += std::string(id) + "::" + std::to_string(out_->nodes.size());
  }
  subtree_instance_lines_.emplace(instance, line);

  const int32_t index = static_cast<int32_t>(out_->nodes.size());
  out_->nodes.emplace_back();
  {
    CompiledNode& node = out_->nodes.back();
    node.kind = NodeKind::kSubTree;
    node.id = "SubTree";
    node.subtree_id = id;
    node.name = std::move(name);
    node.path = path;
    node.line = line;
    node.ports = &NoPorts();
    node.doc = static_cast<int16_t>(out_->compile_doc);
  }
  BTRL_RETURN_IF_ERROR(BindConditions(&out_->nodes[index], attrs, scope));
  const XMLElement* top = tree->second.element->FirstChildElement();
  subtree_stack_.push_back(id);
  subtree_instances_.push_back(std::move(instance));
  const int saved_doc = out_->compile_doc;
  out_->compile_doc = tree->second.doc;
  auto child = Expand(top, sub_scope, path + "/" + Segment(top), depth + 1);
  out_->compile_doc = saved_doc;
  subtree_instances_.pop_back();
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
