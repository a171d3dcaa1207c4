// Leaf node bases: the classes user node types derive from (BT.CPP's ConditionNode, SyncActionNode
// and StatefulActionNode). The engine ticks them; they never tick anything themselves.
//
// A node type T is constructed once per TreeInstance with `T(const NodeInit&)` or, when registered
// with a host type, `T(const NodeInit&, HostT&)` (see factory.h), and resolves its port handles in
// the constructor. Thread safety: a node instance belongs to one TreeInstance and is called from the
// thread that ticks it. Callbacks must not throw; an exception is caught by the engine and fails the
// tick with an error (TreeInstance::error()).
#pragma once

#include "core/bt/node_status.h"

namespace btrl::bt {

namespace internal {
class Executor;
}  // namespace internal

class LeafNode {
 public:
  virtual ~LeafNode() = default;

 protected:
  LeafNode() = default;
  LeafNode(const LeafNode&) = delete;
  LeafNode& operator=(const LeafNode&) = delete;
};

// A check without side effects, evaluated every time it is ticked.
class ConditionNode : public LeafNode {
 protected:
  // kSuccess or kFailure. Anything else is recorded as an error and treated as kFailure.
  virtual NodeStatus Check() = 0;

 private:
  friend class internal::Executor;
};

// An action that completes within one tick.
class SyncActionNode : public LeafNode {
 protected:
  // kSuccess or kFailure. Anything else is recorded as an error and treated as kFailure.
  virtual NodeStatus Run() = 0;

 private:
  friend class internal::Executor;
};

// An action that may take several ticks (BT.CPP semantics): OnStart() on the tick that finds it
// idle, OnRunning() on each later tick while it is running, OnHalted() when a parent halts it while
// running (it is then idle again, and the next tick calls OnStart()).
class StatefulActionNode : public LeafNode {
 protected:
  // kRunning, kSuccess or kFailure; kIdle is recorded as an error and treated as kFailure.
  virtual NodeStatus OnStart() = 0;
  virtual NodeStatus OnRunning() = 0;
  virtual void OnHalted() {}

 private:
  friend class internal::Executor;
};

}  // namespace btrl::bt
