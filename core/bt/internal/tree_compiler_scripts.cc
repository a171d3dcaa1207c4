// The part of the TreeCompiler that reads what the PortBinder does not: the attributes of the
// built-ins that name blackboard entries, hold scripts or literal statuses (BuiltinNode::raw), the
// scripted pre/post conditions, and the typing of entries only scripts write. Internal to btrl_bt.
#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/text.h"
#include "core/bt/internal/tree_compiler.h"

namespace btrl::bt::internal {
namespace {

// "{key}", "{@key}" or, when `bare` is allowed, a plain key name: the entry's key.
bool ParseEntryName(std::string_view value, bool bare, std::string* key, bool* root) {
  if (ParseBlackboardRef(value, key, root)) return !key->empty() && *key != "=";
  if (!bare) return false;
  std::string_view t = Trim(value);
  *root = !t.empty() && t.front() == '@';
  if (*root) t.remove_prefix(1);
  if (t.empty()) return false;
  for (char c : t) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_';
    if (!ok) return false;
  }
  *key = std::string(t);
  return true;
}

// NodeStatus names for Precondition's `else` and the loops' `if_empty`.
bool ParseStatusName(std::string_view v, NodeStatus* out) {
  v = Trim(v);
  if (v == "SUCCESS") *out = NodeStatus::kSuccess;
  else if (v == "FAILURE") *out = NodeStatus::kFailure;
  else if (v == "RUNNING") *out = NodeStatus::kRunning;
  else if (v == "SKIPPED") *out = NodeStatus::kSkipped;
  else return false;
  return true;
}

PortType LoopItemType(std::string_view id) {
  if (id == "LoopInt") return PortType::kInt;
  if (id == "LoopBool") return PortType::kBool;
  if (id == "LoopDouble") return PortType::kDouble;
  return PortType::kString;
}

}  // namespace

StatusOr<int32_t> TreeCompiler::AddScript(const CompiledNode& node, std::string_view attr,
                                          std::string_view text, int scope) {
  const ScriptKeyResolver resolve = [&](std::string_view key, bool root) {
    return binder_.ResolveKey(scope, key, root);
  };
  auto script = CompileScript(text, resolve, factory_.scripting_enums());
  if (!script.ok()) {
    return Error(node.line, node.id + " " + std::string(attr) + "=\"" + std::string(text) +
                                "\": " + script.status().message());
  }
  for (const ScriptExpr& e : script->exprs) {
    if (e.op == ScriptOp::kCreate) out_->slots[e.slot].declared = true;
  }
  out_->scripts.push_back(std::move(script).value());
  return static_cast<int32_t>(out_->scripts.size() - 1);
}

Status TreeCompiler::BindConditions(CompiledNode* node, const std::vector<XmlAttr>& attrs,
                                    int scope) {
  static constexpr std::string_view kPre[] = {"_failureIf", "_successIf", "_skipIf", "_while"};
  static constexpr std::string_view kPost[] = {"_onSuccess", "_onFailure", "_onHalted", "_post"};
  NodeConditions c;
  bool any = false;
  for (const XmlAttr& a : attrs) {
    if (a.name.empty() || a.name.front() != '_') continue;
    for (int k = 0; k < NodeConditions::kNumPre; ++k) {
      if (a.name != kPre[k]) continue;
      BTRL_ASSIGN_OR_RETURN(c.pre[k], AddScript(*node, a.name, a.value, scope));
      any = true;
    }
    for (int k = 0; k < NodeConditions::kNumPost; ++k) {
      if (a.name != kPost[k]) continue;
      BTRL_ASSIGN_OR_RETURN(c.post[k], AddScript(*node, a.name, a.value, scope));
      any = true;
    }
  }
  if (any) {
    out_->conditions.push_back(c);
    node->conditions = static_cast<int32_t>(out_->conditions.size() - 1);
  }
  return Status::Ok();
}

Status TreeCompiler::BindRaw(CompiledNode* node, const std::vector<XmlAttr>& raw, int scope) {
  const auto find = [&](std::string_view name) -> const XmlAttr* {
    for (const XmlAttr& a : raw) {
      if (a.name == name) return &a;
    }
    return nullptr;
  };
  const auto require = [&](std::string_view name) -> StatusOr<const XmlAttr*> {
    const XmlAttr* a = find(name);
    if (a == nullptr) {
      return Error(node->line, "missing required port '" + std::string(name) + "' of " + node->id);
    }
    return a;
  };
  // An entry name: {key}, {@key} or a bare key; its slot (not typed: the node adapts).
  const auto entry = [&](std::string_view name, bool bare) -> StatusOr<int32_t> {
    BTRL_ASSIGN_OR_RETURN(const XmlAttr* a, require(name));
    std::string key;
    bool root = false;
    if (!ParseEntryName(a->value, bare, &key, &root)) {
      return Error(node->line, node->id + " " + std::string(name) +
                                   ": expected a blackboard entry such as {key}, got " +
                                   Quoted(a->value));
    }
    const int slot = binder_.ResolveKey(scope, key, root);
    out_->slots[slot].declared = true;
    return slot;
  };
  const auto literal_bool = [&](std::string_view name, bool fallback) -> StatusOr<int32_t> {
    const XmlAttr* a = find(name);
    if (a == nullptr) return fallback ? 1 : 0;
    auto v = ParsePortValue(PortType::kBool, a->value);
    if (!v.ok()) return Error(node->line, node->id + " " + std::string(name) + ": " + v.status().message());
    return std::get<bool>(*v) ? 1 : 0;
  };
  const auto literal_status = [&](std::string_view name, NodeStatus fallback) -> StatusOr<int32_t> {
    const XmlAttr* a = find(name);
    NodeStatus st = fallback;
    if (a != nullptr && !ParseStatusName(a->value, &st)) {
      return Error(node->line, node->id + " " + std::string(name) +
                                   ": expected SUCCESS, FAILURE, RUNNING or SKIPPED, got " +
                                   Quoted(a->value));
    }
    return static_cast<int32_t>(st);
  };
  // A literal, or a blackboard entry {key}: (slot or -1, text).
  const auto value = [&](std::string_view name) -> Status {
    BTRL_ASSIGN_OR_RETURN(const XmlAttr* a, require(name));
    std::string key;
    bool root = false;
    if (ParseEntryName(a->value, false, &key, &root)) {
      const int slot = binder_.ResolveKey(scope, key, root);
      out_->slots[slot].declared = true;
      node->slots.push_back(slot);
      node->texts.emplace_back();
    } else {
      node->slots.push_back(-1);
      node->texts.emplace_back(a->value);
    }
    return Status::Ok();
  };

  switch (node->kind) {
    case NodeKind::kScript:
    case NodeKind::kScriptCondition: {
      BTRL_ASSIGN_OR_RETURN(const XmlAttr* a, require("code"));
      BTRL_ASSIGN_OR_RETURN(node->script, AddScript(*node, "code", a->value, scope));
      return Status::Ok();
    }
    case NodeKind::kPrecondition: {
      BTRL_ASSIGN_OR_RETURN(const XmlAttr* a, require("if"));
      BTRL_ASSIGN_OR_RETURN(node->script, AddScript(*node, "if", a->value, scope));
      BTRL_ASSIGN_OR_RETURN(node->param, literal_status("else", NodeStatus::kFailure));
      return Status::Ok();
    }
    case NodeKind::kSetBlackboard: {
      BTRL_ASSIGN_OR_RETURN(const int32_t out, entry("output_key", true));
      node->slots.push_back(out);
      node->texts.emplace_back();
      return value("value");
    }
    case NodeKind::kUnsetBlackboard: {
      BTRL_ASSIGN_OR_RETURN(const int32_t slot, entry("key", true));
      node->slots.push_back(slot);
      return Status::Ok();
    }
    case NodeKind::kWasEntryUpdated:
    case NodeKind::kSkipUnlessUpdated:
    case NodeKind::kWaitValueUpdate: {
      BTRL_ASSIGN_OR_RETURN(const int32_t slot, entry("entry", true));
      node->slots.push_back(slot);
      return Status::Ok();
    }
    case NodeKind::kTryCatch: {
      BTRL_ASSIGN_OR_RETURN(node->param, literal_bool("catch_on_halt", false));
      return Status::Ok();
    }
    case NodeKind::kRunOnce: {
      BTRL_ASSIGN_OR_RETURN(node->param, literal_bool("then_skip", true));
      return Status::Ok();
    }
    case NodeKind::kSwitch: {
      const BuiltinNode* b = FindBuiltin(node->id);
      for (std::string_view name : b->raw) BTRL_RETURN_IF_ERROR(value(name));
      return Status::Ok();
    }
    case NodeKind::kLoop: {
      node->value_type = LoopItemType(node->id);
      BTRL_ASSIGN_OR_RETURN(node->param, literal_status("if_empty", NodeStatus::kSuccess));
      BTRL_ASSIGN_OR_RETURN(const XmlAttr* q, require("queue"));
      std::string key;
      bool root = false;
      if (ParseEntryName(q->value, false, &key, &root)) {
        const int slot = binder_.ResolveKey(scope, key, root);
        out_->slots[slot].declared = true;
        node->slots.push_back(slot);
      } else {
        node->slots.push_back(-1);
        std::string_view rest = q->value;
        while (!Trim(rest).empty()) {
          const size_t semi = rest.find(';');
          const std::string_view item = rest.substr(0, semi);
          auto v = ParsePortValue(node->value_type, node->value_type == PortType::kString ? item : Trim(item));
          if (!v.ok()) {
            return Error(node->line, node->id + " queue item " + Quoted(item) + ": " +
                                         v.status().message());
          }
          node->values.push_back(std::move(v).value());
          if (semi == std::string_view::npos) break;
          rest.remove_prefix(semi + 1);
        }
      }
      if (const XmlAttr* v = find("value"); v != nullptr) {
        std::string vkey;
        bool vroot = false;
        if (!ParseEntryName(v->value, true, &vkey, &vroot)) {
          return Error(node->line, node->id + " value: expected a blackboard entry, got " +
                                       Quoted(v->value));
        }
        const int slot = binder_.ResolveKey(scope, vkey, vroot);
        out_->slots[slot].declared = true;
        BTRL_RETURN_IF_ERROR(binder_.TypeSlot(slot, ValueType{node->value_type}, node->line,
                                              "port 'value' of " + node->id));
        node->slots.push_back(slot);
      } else {
        node->slots.push_back(-1);
      }
      return Status::Ok();
    }
    default:
      return Status::Ok();
  }
}

Status TreeCompiler::FinishScripts() {
  // Entries only scripts (or SetBlackboard) write get the type of the value first written to them,
  // so `counter := 0` makes a number and `msg := 'hi'` a string. Two passes follow chains a := b.
  const auto slot_type = [&](int slot) {
    const SlotDef& d = out_->slots[slot];
    return d.typed ? static_cast<int>(d.type) : -1;
  };
  for (int pass = 0; pass < 2; ++pass) {
    for (const Script& script : out_->scripts) {
      for (size_t i = 0; i < script.exprs.size(); ++i) {
        const ScriptExpr& e = script.exprs[i];
        if (e.op < ScriptOp::kCreate) continue;
        SlotDef& d = out_->slots[e.slot];
        if (d.typed || d.initial) continue;
        const int t = InferScriptType(script, e.a, slot_type);
        if (t < 0 || t == static_cast<int>(PortType::kCustom)) continue;
        d.typed = true;
        d.type = static_cast<PortType>(t);
      }
    }
  }
  for (const CompiledNode& n : out_->nodes) {
    if (n.kind != NodeKind::kSetBlackboard || n.slots[1] < 0) continue;
    SlotDef& to = out_->slots[n.slots[0]];
    const SlotDef& from = out_->slots[n.slots[1]];
    if (!to.typed && from.typed) {
      to.typed = true;
      to.type = from.type;
      to.custom = from.custom;
    }
  }
  return Status::Ok();
}

}  // namespace btrl::bt::internal
