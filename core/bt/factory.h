// Factory: the registry of user node types (conditions, actions, and control nodes and
// decorators) by ID, which Tree::FromText consults to parse XML. The built-in control nodes and decorators (Sequence, ReactiveSequence,
// Parallel, Inverter, Timeout, ...) and AlwaysSuccess / AlwaysFailure are known to every factory.
//
//   Factory f;
//   BTRL_RETURN_IF_ERROR(f.Register<NotColliding, SimWorld>("NotColliding"));
//   BTRL_RETURN_IF_ERROR(f.Register<AlwaysOk>("AlwaysOk"));
//
// T derives from ConditionNode, SyncActionNode, StatefulActionNode, ControlNode or DecoratorNode
// (parent_node.h; that decides its kind), may
// declare `static PortList ProvidedPorts()`, and is constructible as T(const NodeInit&), or as
// T(const NodeInit&, HostT&) when registered with a host type: at instantiation the instance's Host
// is dynamic_cast to HostT, and a null or mismatching host fails TreeInstance creation with a
// message naming the node and the expected host type. Exceptions thrown by a constructor are
// caught and reported the same way.
//
// Thread safety: Register is not thread-safe; a factory that is no longer modified may be read
// (parsed against) from many threads. A parsed Tree keeps what it needs, so the factory may be
// destroyed before the trees built with it.
#pragma once

#include <concepts>
#include <exception>
#include <functional>
#include <initializer_list>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "core/bt/host.h"
#include "core/bt/leaf_node.h"
#include "core/bt/node_init.h"
#include "core/bt/parent_node.h"
#include "core/bt/port.h"
#include "core/common/status.h"

namespace btrl::bt {

// The kind of a registered node type (leaves, and since user controls exist, parents too).
enum class LeafKind : uint8_t { kCondition, kSyncAction, kStatefulAction, kControl, kDecorator };

struct NodeManifest;

namespace internal {

using LeafBuilder = StatusOr<std::unique_ptr<LeafNode>> (*)(const NodeInit& init, Host* host,
                                                            const NodeManifest& manifest);

std::string DemangledName(const std::type_info& type);
Status HostMismatchError(const NodeInit& init, const NodeManifest& manifest, const Host* host);
Status ConstructorError(const NodeInit& init, const char* what);

template <class T>
constexpr LeafKind KindOf() {
  constexpr int bases = int(std::is_base_of_v<ConditionNode, T>) +
                        int(std::is_base_of_v<SyncActionNode, T>) +
                        int(std::is_base_of_v<StatefulActionNode, T>) +
                        int(std::is_base_of_v<ControlNode, T>) +
                        int(std::is_base_of_v<DecoratorNode, T>);
  static_assert(bases == 1,
                "a node type derives from exactly one of ConditionNode, SyncActionNode, "
                "StatefulActionNode, ControlNode and DecoratorNode");
  if constexpr (std::is_base_of_v<ConditionNode, T>) return LeafKind::kCondition;
  if constexpr (std::is_base_of_v<SyncActionNode, T>) return LeafKind::kSyncAction;
  if constexpr (std::is_base_of_v<ControlNode, T>) return LeafKind::kControl;
  if constexpr (std::is_base_of_v<DecoratorNode, T>) return LeafKind::kDecorator;
  return LeafKind::kStatefulAction;
}

template <class T>
PortList ProvidedPortsOf() {
  if constexpr (requires { { T::ProvidedPorts() } -> std::convertible_to<PortList>; }) {
    return T::ProvidedPorts();
  } else {
    return {};
  }
}

// HostT == void: constructed from the NodeInit alone.
template <class T, class HostT>
StatusOr<std::unique_ptr<LeafNode>> BuildLeaf(const NodeInit& init, Host* host,
                                              const NodeManifest& manifest) {
  try {
    if constexpr (std::is_void_v<HostT>) {
      return std::unique_ptr<LeafNode>(std::make_unique<T>(init));
    } else {
      HostT* typed = host == nullptr ? nullptr : dynamic_cast<HostT*>(host);
      if (typed == nullptr) return HostMismatchError(init, manifest, host);
      return std::unique_ptr<LeafNode>(std::make_unique<T>(init, *typed));
    }
  } catch (const std::exception& e) {
    return ConstructorError(init, e.what());
  } catch (...) {
    return ConstructorError(init, "unknown exception");
  }
}

}  // namespace internal

// What the factory knows about one registered node type.
struct NodeManifest {
  std::string id;
  LeafKind kind = LeafKind::kSyncAction;
  PortList ports;
  std::string host_type;  // the HostT it needs (demangled), or "" when it needs none
  internal::LeafBuilder build = nullptr;
};

class Factory {
 public:
  Factory() = default;
  Factory(const Factory&) = default;
  Factory& operator=(const Factory&) = default;

  // Fails (and changes nothing) when `id` is empty, contains characters other than letters, digits
  // and '_', is already registered, or names a built-in node or an XML keyword (SubTree, Action,
  // BehaviorTree, ...); or when ProvidedPorts() is invalid (see ValidatePortList).
  template <class T>
  Status Register(std::string id) {
    static_assert(std::is_constructible_v<T, const NodeInit&>,
                  "T needs a constructor T(const NodeInit&); for T(const NodeInit&, HostT&) "
                  "use Register<T, HostT>");
    return Add(MakeManifest<T, void>(std::move(id)));
  }

  template <class T, class HostT>
  Status Register(std::string id) {
    static_assert(std::is_base_of_v<Host, HostT>, "HostT must derive from btrl::bt::Host");
    static_assert(std::is_constructible_v<T, const NodeInit&, HostT&>,
                  "T needs a constructor T(const NodeInit&, HostT&)");
    return Add(MakeManifest<T, HostT>(std::move(id)));
  }

  // The registered type with this ID (built-ins are not listed), or nullptr.
  std::shared_ptr<const NodeManifest> Find(std::string_view id) const;
  std::vector<std::string> RegisteredIds() const;

  // A BT.CPP v4 document `<root BTCPP_format="4"><TreeNodesModel>...</TreeNodesModel></root>`
  // describing the registered types and their ports, for Groot.
  std::string TreeNodesModelXml() const;

  // BT.CPP's registerBehaviorTreeFromText / FromFile: the document's BehaviorTrees (and those of
  // the files it <include>s, relative to the file) become available to every tree parsed with this
  // factory, as SubTrees, and by ID through Tree::Create(factory, id). Fails (changing nothing)
  // on malformed XML, an unreadable or cyclic include, or a tree ID already registered. Node IDs
  // are checked when a tree is created, not here (a document may use nodes registered later).
  Status RegisterBehaviorTreeFromText(std::string xml, std::string source_name = "<string>");
  Status RegisterBehaviorTreeFromFile(const std::string& path);
  // IDs of the registered BehaviorTrees, in registration order.
  const std::vector<std::string>& RegisteredBehaviorTrees() const { return tree_ids_; }

  // Names scripts may use for integer constants (BT.CPP's registerScriptingEnum). Fails when the
  // name is not an identifier or is already registered with another value.
  Status RegisterScriptingEnum(std::string name, int value);
  // Every value of an enum type, e.g. RegisterScriptingEnums<Color>({{"RED", Color::kRed}, ...}).
  template <class E>
  Status RegisterScriptingEnums(std::initializer_list<std::pair<std::string, E>> values) {
    static_assert(std::is_enum_v<E>, "RegisterScriptingEnums takes the values of an enum type");
    for (const auto& [name, v] : values) {
      BTRL_RETURN_IF_ERROR(RegisterScriptingEnum(name, static_cast<int>(v)));
    }
    return Status::Ok();
  }
  const std::map<std::string, int, std::less<>>& scripting_enums() const { return enums_; }

  struct Document {
    std::string text;
    std::string source;  // file path (includes resolve against it) or a name
  };
  const std::vector<std::shared_ptr<const Document>>& documents() const { return documents_; }

 private:
  template <class T, class HostT>
  static NodeManifest MakeManifest(std::string id) {
    NodeManifest m;
    m.id = std::move(id);
    m.kind = internal::KindOf<T>();
    m.ports = internal::ProvidedPortsOf<T>();
    if constexpr (!std::is_void_v<HostT>) m.host_type = internal::DemangledName(typeid(HostT));
    m.build = &internal::BuildLeaf<T, HostT>;
    return m;
  }

  Status Add(NodeManifest manifest);

  std::map<std::string, std::shared_ptr<const NodeManifest>, std::less<>> manifests_;
  std::vector<std::shared_ptr<const Document>> documents_;
  std::vector<std::string> tree_ids_;
  std::map<std::string, int, std::less<>> enums_;
};

}  // namespace btrl::bt
