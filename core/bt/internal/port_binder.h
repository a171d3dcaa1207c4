// PortBinder: binds the ports of each node the TreeCompiler creates to a literal (converted at load
// time), a learnable parameter (`learn(lo, hi)`) or a blackboard slot, with BT.CPP v4's blackboard
// scoping: one blackboard per SubTree, connected to its parent only through the SubTree's remapping
// attributes (`port="{parent_key}"`, `port="{=}"`, `port="literal"`) or `_autoremap="true"`, and
// `{@key}` for the root blackboard. Every blackboard entry of the expanded tree becomes one typed
// slot; ports that share an entry must agree on its type. Internal to btrl_bt.
//
// Thread safety: none; one binder per compilation.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "core/bt/internal/compiled_tree.h"
#include "core/common/status.h"

namespace btrl::bt::internal {

struct XmlAttr {
  std::string_view name;
  std::string_view value;
};

// True when `value` is a blackboard reference "{key}" (blanks around allowed); sets *key to the
// trimmed inside and *root to whether it starts with '@' (then stripped).
bool ParseBlackboardRef(std::string_view value, std::string* key, bool* root);

class PortBinder {
 public:
  // Writes literals, slots, learnable ranges, root keys and the parameter space into *out.
  explicit PortBinder(CompiledTree* out);

  // Forgets everything bound so far (between the validation passes of the compiler).
  void Reset();

  // Scope 0 is the main tree's (root) blackboard.
  static constexpr int kRootScope = 0;
  int NewScope(int parent, bool autoremap);

  // One remapping attribute of a <SubTree> element at `line`, for the subtree's `scope`.
  Status AddRemap(int scope, const XmlAttr& attr, int line);

  // Binds every declared port of `node` from its port attributes (names already known to be
  // attributes that are not ID / name / _*). Fails on an unknown attribute, a missing required
  // port, a value that does not convert, a type conflict on a blackboard entry, or a misplaced or
  // malformed learn(). A node with learnable ports gets the next ParameterizedAction index.
  Status BindNode(CompiledNode* node, const std::vector<XmlAttr>& attrs, int scope);

  // Types the entries no port used (std::string), fills root_keys and the ParameterSpace.
  void Finish();

  // The slot of blackboard entry `key` as seen from `scope` (`root`: the root blackboard's),
  // created when new; its type is left as it is (scripts and SetBlackboard adapt to it).
  int ResolveKey(int scope, std::string_view key, bool root);

  // Fixes or checks the type of a slot for a port; `user` names the port for messages.
  Status TypeSlot(int slot, const ValueType& type, int line, const std::string& user);

 private:
  struct Remap {
    std::string target;
    bool root = false;
  };
  struct Scope {
    int parent = -1;
    bool autoremap = false;
    std::map<std::string, Remap, std::less<>> remaps;
    std::map<std::string, int, std::less<>> locals;
  };

  Status BindValue(CompiledNode* node, size_t port, std::string_view value, int scope,
                   std::vector<ParamComponent>* components);
  Status BindLearnable(CompiledNode* node, size_t port, std::string_view value,
                       std::vector<ParamComponent>* components);
  int ResolveSlot(int scope, std::string key);
  int NewSlot(int scope, const std::string& key, int line);
  Status Error(int line, const std::string& message) const;

  CompiledTree* out_;
  std::vector<Scope> scopes_;
  std::vector<int> slot_lines_;  // where each slot was created or typed, for messages
  std::vector<ParameterizedAction> actions_;
};

}  // namespace btrl::bt::internal
