#include "core/bt/internal/port_binder.h"

#include <charconv>
#include <cmath>

#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/text.h"

namespace btrl::bt::internal {
namespace {

// "learn" followed by '(' (blanks allowed between): the value is meant as a learnable range.
bool LooksLikeLearn(std::string_view value) {
  std::string_view t = Trim(value);
  if (t.substr(0, 5) != "learn") return false;
  t = Trim(t.substr(5));
  return !t.empty() && t.front() == '(';
}

bool ParseFiniteDouble(std::string_view text, double* out) {
  const std::string_view t = Trim(text);
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), *out);
  return !t.empty() && ec == std::errc() && end == t.data() + t.size() && std::isfinite(*out);
}

// learn(lo, hi) with finite lo < hi; the message says what is wrong.
Status ParseLearnBounds(std::string_view value, double* lo, double* hi) {
  std::string_view t = Trim(value);
  t = Trim(t.substr(5));  // after "learn"
  if (t.size() < 2 || t.back() != ')') {
    return InvalidArgumentError("malformed learn(): expected learn(lo, hi), got " + Quoted(value));
  }
  const std::string_view inside = t.substr(1, t.size() - 2);
  const size_t comma = inside.find(',');
  if (comma == std::string_view::npos || inside.find(',', comma + 1) != std::string_view::npos) {
    return InvalidArgumentError("learn() needs exactly two bounds, as learn(lo, hi), got " +
                                Quoted(value));
  }
  const std::string_view lo_text = inside.substr(0, comma);
  const std::string_view hi_text = inside.substr(comma + 1);
  if (!ParseFiniteDouble(lo_text, lo) || !ParseFiniteDouble(hi_text, hi)) {
    return InvalidArgumentError("learn() bounds must be finite numbers, got " + Quoted(value));
  }
  if (!(*lo < *hi)) {
    return InvalidArgumentError("learn() lower bound must be below the upper bound, got " +
                                Quoted(value));
  }
  return Status::Ok();
}

std::string PortNames(const PortList& ports) {
  if (ports.empty()) return "it has no ports";
  std::string s = "its ports are ";
  for (size_t i = 0; i < ports.size(); ++i) {
    if (i > 0) s += ", ";
    s += ports[i].name();
  }
  return s;
}

bool IsKeyName(std::string_view s) {
  if (s.empty() || (s.front() >= '0' && s.front() <= '9')) return false;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '@';
    if (!ok) return false;
  }
  return true;
}

}  // namespace

int PortBinder::ResolveKey(int scope, std::string_view key, bool root) {
  return ResolveSlot(root ? kRootScope : scope, std::string(key));
}

bool ParseBlackboardRef(std::string_view value, std::string* key, bool* root) {
  const std::string_view t = Trim(value);
  if (t.size() < 2 || t.front() != '{' || t.back() != '}') return false;
  std::string_view inside = Trim(t.substr(1, t.size() - 2));
  *root = !inside.empty() && inside.front() == '@';
  if (*root) inside.remove_prefix(1);
  *key = std::string(inside);
  return true;
}

PortBinder::PortBinder(CompiledTree* out) : out_(out) { Reset(); }

void PortBinder::Reset() {
  scopes_.assign(1, Scope{});
  slot_lines_.clear();
  actions_.clear();
  out_->literals.clear();
  out_->slots.clear();
  out_->learn_initial.clear();
  out_->root_keys.clear();
}

int PortBinder::NewScope(int parent, bool autoremap) {
  Scope s;
  s.parent = parent;
  s.autoremap = autoremap;
  scopes_.push_back(std::move(s));
  return static_cast<int>(scopes_.size()) - 1;
}

Status PortBinder::Error(int line, const std::string& message) const {
  return InvalidArgumentError(out_->Where(line) + message);
}

Status PortBinder::AddRemap(int scope, const XmlAttr& attr, int line) {
  const std::string name(attr.name);
  Scope& s = scopes_[scope];
  if (s.remaps.count(name) != 0 || s.locals.count(name) != 0) {
    return Error(line, "SubTree port '" + name + "' is remapped twice");
  }
  std::string key;
  bool root = false;
  if (ParseBlackboardRef(attr.value, &key, &root)) {
    if (key == "=") key = name;
    if (key.empty()) return Error(line, "SubTree port '" + name + "': empty blackboard key {}");
    s.remaps[name] = Remap{std::move(key), root};
    return Status::Ok();
  }
  if (LooksLikeLearn(attr.value)) {
    return Error(line, "SubTree port '" + name +
                           "': learn() cannot be passed through a SubTree; put it on the "
                           "Action Node's port");
  }
  // A literal: the subtree's own entry, holding the text until a port fixes its type.
  const int slot = NewSlot(scope, name, line);
  out_->slots[slot].initial = PortValue(std::string(attr.value));
  return Status::Ok();
}

int PortBinder::NewSlot(int scope, const std::string& key, int line) {
  SlotDef def;
  def.key = key;
  out_->slots.push_back(std::move(def));
  slot_lines_.push_back(line);
  const int slot = static_cast<int>(out_->slots.size()) - 1;
  scopes_[scope].locals[key] = slot;
  return slot;
}

int PortBinder::ResolveSlot(int scope, std::string key) {
  // Explicit remapping first, then the scope's own entries, then autoremapping to the parent
  // (never for "_private" keys, as in BT.CPP), else a new entry in this scope.
  while (true) {
    Scope& s = scopes_[scope];
    if (auto r = s.remaps.find(key); r != s.remaps.end()) {
      const int next = r->second.root ? kRootScope : s.parent;
      key = r->second.target;
      scope = next;
      continue;
    }
    if (auto l = s.locals.find(key); l != s.locals.end()) return l->second;
    if (s.autoremap && s.parent >= 0 && key.front() != '_') {
      scope = s.parent;
      continue;
    }
    return NewSlot(scope, key, 0);
  }
}

Status PortBinder::TypeSlot(int slot, const ValueType& type, int line, const std::string& user) {
  SlotDef& def = out_->slots[slot];
  def.port_typed = true;
  if (!def.typed) {
    def.typed = true;
    def.type = type.type;
    def.custom = type.custom;
    if (def.initial && type.type != PortType::kString) {
      auto v = ParsePortValue(type, std::get<std::string>(*def.initial), &out_->enums);
      if (!v.ok()) {
        return Error(slot_lines_[slot], "SubTree port '" + def.key + "' is used as " +
                                            type.name() + " by " + user + " (line " +
                                            std::to_string(line) + "): " + v.status().message());
      }
      def.initial = std::move(v).value();
    }
    if (slot_lines_[slot] == 0) slot_lines_[slot] = line;
    return Status::Ok();
  }
  if (!(ValueType{def.type, def.custom} == type)) {
    return Error(line, user + " has type " + type.name() + ", but blackboard entry '" +
                           def.key + "' already has type " +
                           ValueType{def.type, def.custom}.name() +
                           " (line " + std::to_string(slot_lines_[slot]) + ")");
  }
  return Status::Ok();
}

Status PortBinder::BindNode(CompiledNode* node, const std::vector<XmlAttr>& attrs, int scope) {
  const PortList& ports = *node->ports;
  for (const XmlAttr& a : attrs) {
    bool known = false;
    for (const PortInfo& p : ports) known = known || p.name() == a.name;
    if (!known) {
      return Error(node->line, "unknown attribute '" + std::string(a.name) + "' in " + node->id +
                                   ": it is not a port of " + node->id + " (" + PortNames(ports) +
                                   ")");
    }
  }
  node->bindings.assign(ports.size(), PortBinding{});
  std::vector<ParamComponent> components;
  for (size_t k = 0; k < ports.size(); ++k) {
    const PortInfo& p = ports[k];
    const XmlAttr* attr = nullptr;
    for (const XmlAttr& a : attrs) {
      if (a.name == p.name()) attr = &a;
    }
    if (attr != nullptr) {
      BTRL_RETURN_IF_ERROR(BindValue(node, k, attr->value, scope, &components));
    } else if (p.default_text() != nullptr) {
      // As if the XML wrote it (BT.CPP binds a port's default string the same way).
      BTRL_RETURN_IF_ERROR(BindValue(node, k, *p.default_text(), scope, &components));
    } else if (p.default_value() != nullptr) {
      out_->literals.push_back(*p.default_value());
      node->bindings[k] = {PortBinding::Kind::kLiteral,
                           static_cast<int>(out_->literals.size()) - 1, {}};
    } else if (p.direction() != PortDirection::kOutput) {
      std::string msg = "missing required port '" + p.name() + "' of " + node->id;
      if (!p.description().empty()) msg += " (" + p.description() + ")";
      return Error(node->line, msg);
    }  // else: an output left unconnected
  }
  if (!components.empty()) {
    ParameterizedAction a;
    a.index = static_cast<int>(actions_.size()) + 1;
    a.node_id = node->id;
    a.node_name = node->name;
    a.path = node->path;
    a.line = node->line;
    node->an_index = a.index;
    node->learn_offset = static_cast<int>(out_->learn_initial.size() - components.size());
    a.components = std::move(components);
    actions_.push_back(std::move(a));
  }
  return Status::Ok();
}

Status PortBinder::BindValue(CompiledNode* node, size_t port, std::string_view value, int scope,
                             std::vector<ParamComponent>* components) {
  const PortInfo& p = (*node->ports)[port];
  const std::string user = "port '" + p.name() + "' of " + node->id;
  std::string key;
  bool root = false;
  if (ParseBlackboardRef(value, &key, &root)) {
    if (key == "=") key = p.name();
    if (key.empty()) return Error(node->line, user + ": empty blackboard key {}");
    const int slot = ResolveSlot(root ? kRootScope : scope, key);
    BTRL_RETURN_IF_ERROR(TypeSlot(slot, p.value_type(), node->line, user));
    out_->slots[slot].declared = true;
    node->bindings[port] = {PortBinding::Kind::kBlackboard, slot, std::string(Trim(value))};
    return Status::Ok();
  }
  if (LooksLikeLearn(value)) return BindLearnable(node, port, value, components);
  if (p.direction() != PortDirection::kInput && IsKeyName(Trim(value))) {
    // BT.CPP reads an output port's bare value as the key: output_key="goal" is {goal}.
    return BindValue(node, port, "{" + std::string(Trim(value)) + "}", scope, components);
  }
  if (p.direction() != PortDirection::kInput) {
    return Error(node->line, user + " is an " + PortDirectionName(p.direction()) +
                                 " port: its value must be a blackboard reference such as {key}, "
                                 "got " + Quoted(value));
  }
  auto v = ParsePortValue(p.value_type(), value, &out_->enums);
  if (!v.ok()) return Error(node->line, "bad value for " + user + ": " + v.status().message());
  out_->literals.push_back(std::move(v).value());
  // The text is kept as written: an enum port reads "RED", and loggers show "RED", not 0.
  node->bindings[port] = {PortBinding::Kind::kLiteral,
                          static_cast<int>(out_->literals.size()) - 1, std::string(value)};
  return Status::Ok();
}

Status PortBinder::BindLearnable(CompiledNode* node, size_t port, std::string_view value,
                                 std::vector<ParamComponent>* components) {
  const PortInfo& p = (*node->ports)[port];
  const std::string user = "port '" + p.name() + "' of " + node->id;
  if (node->manifest == nullptr || CategoryOf(node->kind) != NodeCategory::kAction) {
    return Error(node->line, "learn() on " + user + ": learnable parameters are only allowed on "
                                 "Action Nodes, and " + node->id + " is " +
                                 CategoryWithArticle(CategoryOf(node->kind)) + " node" +
                                 (node->manifest == nullptr ? " (built-in)" : ""));
  }
  if (p.direction() != PortDirection::kInput || p.type() != PortType::kDouble) {
    return Error(node->line, "learn() on " + user + ": needs a double input port, but it is " +
                                 PortDirectionName(p.direction()) + " " + PortTypeName(p.type()));
  }
  double lo = 0.0;
  double hi = 0.0;
  const Status bounds = ParseLearnBounds(value, &lo, &hi);
  if (!bounds.ok()) return Error(node->line, user + ": " + bounds.message());
  components->push_back(ParamComponent{p.name(), lo, hi});
  out_->learn_initial.push_back(0.5 * (lo + hi));
  node->bindings[port] = {PortBinding::Kind::kLearnable,
                          static_cast<int>(out_->learn_initial.size()) - 1, {}};
  return Status::Ok();
}

void PortBinder::Finish() {
  for (SlotDef& def : out_->slots) {
    if (!def.typed) {
      def.typed = true;
      def.type = PortType::kString;
    }
  }
  out_->root_keys.assign(scopes_[kRootScope].locals.begin(), scopes_[kRootScope].locals.end());
  out_->space = ParameterSpace(std::move(actions_));
  actions_.clear();
}

}  // namespace btrl::bt::internal
