// NodeInit: what a leaf node's constructor receives: typed handles to its ports, the instance's
// clock, and where the node sits in the XML (ID, name, path, line) for its own messages.
//
//   explicit MoveRelative(const NodeInit& init)
//       : dx_(init.Input<double>("dx")), dz_(init.Input<double>("dz")) {}
//
// Asking for a port the node type did not declare, with another type than declared, or an input
// handle to an output-only port (and vice versa) is a bug in the node type: the handle is unbound
// and TreeInstance creation fails with a message naming the node and the port.
//
// Lifetime and thread safety: a NodeInit is valid only during the constructor call; the handles
// and clock() it hands out stay valid for the lifetime of the TreeInstance.
#pragma once

#include <string>
#include <string_view>

#include "core/bt/port.h"
#include "core/bt/port_handles.h"
#include "core/common/clock.h"

namespace btrl::bt {

namespace internal {

class Executor;

// Where a port handle points; value == nullptr when the port could not be bound.
struct PortAccess {
  void* value = nullptr;
  bool* set = nullptr;
  uint32_t* seq = nullptr;
  NodeContext* ctx = nullptr;
  int port = -1;
};

}  // namespace internal

class NodeInit {
 public:
  NodeInit(const NodeInit&) = delete;
  NodeInit& operator=(const NodeInit&) = delete;

  // A handle for an input (or inout) port declared with type T.
  template <PortValueType T>
  ::btrl::bt::Input<T> Input(std::string_view port) const {
    const internal::PortAccess a = Bind(port, ValueTypeOf<T>(), /*write=*/false);
    if (a.value == nullptr) return {};
    return ::btrl::bt::Input<T>(static_cast<const T*>(a.value), a.set, a.ctx, a.port);
  }

  // A handle for an output (or inout) port declared with type T; unconnected when the XML does not
  // map the port to a blackboard entry.
  template <PortValueType T>
  ::btrl::bt::Output<T> Output(std::string_view port) const {
    const internal::PortAccess a = Bind(port, ValueTypeOf<T>(), /*write=*/true);
    if (a.value == nullptr) return {};
    return ::btrl::bt::Output<T>(static_cast<T*>(a.value), a.set, a.seq);
  }

  // The instance's clock (InstanceOptions::clock, or the instance's own SteadyClock).
  const Clock& clock() const;
  // The registration ID ("MoveRelative"), the name (the XML `name`, else the ID), the unique path in
  // the expanded tree ("MainTree/ReactiveSequence/Sequence/MoveRelative[2]") and the XML line.
  const std::string& id() const;
  const std::string& name() const;
  const std::string& path() const;
  int line() const;
  // 1..n when the node has learnable ports (its ParameterizedAction::index), else 0.
  int an_index() const;

 private:
  friend class internal::Executor;

  NodeInit(internal::Executor* exec, int node) : exec_(exec), node_(node) {}

  internal::PortAccess Bind(std::string_view port, const ValueType& type, bool write) const;

  internal::Executor* exec_;
  int node_;
};

}  // namespace btrl::bt
