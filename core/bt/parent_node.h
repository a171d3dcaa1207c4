// ControlNode and DecoratorNode: the bases of user node types that have children (BT.CPP's
// ControlNode and DecoratorNode subclasses registered with registerNodeType), registered like
// leaves: `factory.Register<MyControl>("MyControl")`. A ControlNode takes one or more children, a
// DecoratorNode exactly one; the parser checks the count.
//
//   class Alternate : public ControlNode {   // ticks its children in turn, one per tick
//    public:
//     explicit Alternate(const NodeInit&) {}
//    protected:
//     NodeStatus Tick() override {
//       const NodeStatus s = TickChild(next_);
//       if (s != NodeStatus::kRunning) next_ = (next_ + 1) % child_count();
//       return s;
//     }
//    private:
//     int next_ = 0;
//   };
//
// Semantics (BT.CPP v4): Tick() is called each time the node is ticked and must return kRunning,
// kSuccess, kFailure or kSkipped (kIdle is an error and counts as kFailure). The engine does not
// reset the children when the node finishes: as in BT.CPP, a node that finishes resets its
// children itself (HaltChildren()), or a child that finished keeps its result. When a parent halts
// the node while it runs, OnHalted() is called, then every running child is halted and all are
// reset to idle. TickChild() on a child index out of range, or after a fatal error, returns
// kFailure (the former records an error naming the node). Ports, the clock and a host work as for
// leaves (NodeInit, Register<T, HostT>); learn() is not allowed on their ports.
//
// Thread safety: like leaves (see leaf_node.h); the child calls may only be made from Tick() and
// OnHalted().
#pragma once

#include <cstdint>

#include "core/bt/leaf_node.h"
#include "core/bt/node_status.h"

namespace btrl::bt {

namespace internal {

class Executor;

// What ControlNode and DecoratorNode share: access to the children through the engine.
class ParentNode : public LeafNode {
 protected:
  ParentNode() = default;

  virtual NodeStatus Tick() = 0;
  virtual void OnHalted() {}

  int child_count() const;
  // Ticks child k (0-based) and returns its status.
  NodeStatus TickChild(int k);
  // The child's status now (kIdle before its first tick and after a reset).
  NodeStatus child_status(int k) const;
  // Halts child k if it is running and resets it to idle (BT.CPP's haltChild).
  void HaltChild(int k);
  // HaltChild on every child (BT.CPP's resetChildren).
  void HaltChildren();
  // This node's status before the current tick: kIdle when it starts, kRunning when it resumes.
  NodeStatus status() const { return previous_; }

 private:
  friend class Executor;

  Executor* exec_ = nullptr;
  int32_t node_ = -1;
  NodeStatus previous_ = NodeStatus::kIdle;
};

}  // namespace internal

class ControlNode : public internal::ParentNode {
 protected:
  using ParentNode::child_count;
  using ParentNode::child_status;
  using ParentNode::HaltChild;
  using ParentNode::HaltChildren;
  using ParentNode::status;
  using ParentNode::TickChild;
};

class DecoratorNode : public internal::ParentNode {
 protected:
  using ParentNode::status;
  NodeStatus TickChild() { return ParentNode::TickChild(0); }
  NodeStatus child_status() const { return ParentNode::child_status(0); }
  void HaltChild() { ParentNode::HaltChild(0); }
};

}  // namespace btrl::bt
