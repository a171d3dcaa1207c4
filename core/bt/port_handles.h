// Input<T> and Output<T>: typed handles to one port of one node instance, resolved once when the
// node is constructed (NodeInit::Input / NodeInit::Output) so that reading or writing a port on the
// tick path is a pointer access, never a string lookup.
//
// What a handle points at depends on the XML: a literal converted at load time (shared, read-only),
// a learnable parameter slot the engine fills when the action starts, or a blackboard entry of the
// instance. Handles stay valid for the lifetime of their TreeInstance.
//
// Thread safety: like the TreeInstance they belong to (one thread at a time).
#pragma once

#include <cstdint>
#include <utility>

#include "core/bt/port.h"

namespace btrl::bt {

class NodeInit;

namespace internal {

class NodeContext;

// Called by Input<T>::Get() on a blackboard entry that was never set: records a runtime error on
// the instance naming the node, its XML line, the port and the key, and makes the node fail this
// tick. Does nothing for a handle that is not bound to a node (a default-constructed Input).
void ReportUnsetRead(NodeContext* ctx, int port);

// The "set" flag of handles that were never bound: always false.
extern const bool kNeverSet;

}  // namespace internal

template <PortValueType T>
class Input {
 public:
  // An unbound handle: TryGet() returns nullptr and Get() returns T{}.
  Input() = default;

  // The value, or nullptr when the port reads a blackboard entry that has not been set yet.
  const T* TryGet() const { return *set_ ? value_ : nullptr; }

  // The value. Reading an unset blackboard entry does not crash: it returns T{}, records an error
  // on the instance (TreeInstance::error()) and the node's result this tick becomes kFailure.
  const T& Get() const {
    if (*set_) [[likely]] return *value_;
    return Unset();
  }

 private:
  friend class NodeInit;

  Input(const T* value, const bool* set, internal::NodeContext* ctx, int port)
      : value_(value), set_(set), ctx_(ctx), port_(port) {}

  const T& Unset() const {
    internal::ReportUnsetRead(ctx_, port_);
    static const T kEmpty{};
    return kEmpty;
  }

  const T* value_ = nullptr;
  const bool* set_ = &internal::kNeverSet;
  internal::NodeContext* ctx_ = nullptr;
  int port_ = -1;
};

template <PortValueType T>
class Output {
 public:
  // An unconnected handle: Set() does nothing.
  Output() = default;

  // Writes the blackboard entry the port is connected to (no-op when the XML left it unconnected).
  void Set(const T& value) const {
    if (value_ == nullptr) return;
    *value_ = value;
    *set_ = true;
    ++*seq_;
  }
  void Set(T&& value) const {
    if (value_ == nullptr) return;
    *value_ = std::move(value);
    *set_ = true;
    ++*seq_;
  }

  bool connected() const { return value_ != nullptr; }

 private:
  friend class NodeInit;

  Output(T* value, bool* set, uint32_t* seq) : value_(value), set_(set), seq_(seq) {}

  T* value_ = nullptr;
  bool* set_ = nullptr;
  uint32_t* seq_ = nullptr;
};

}  // namespace btrl::bt
