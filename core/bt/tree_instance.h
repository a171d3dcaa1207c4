// TreeInstance: one episode's mutable state of a parsed Tree: the node states, the leaf node
// objects, the learnable parameter values and the blackboard. Tick() runs one tick of the root
// with BehaviorTree.CPP v4 semantics (as Tree::tickOnce: after the root returns SUCCESS or FAILURE
// the next Tick starts over). The tick path does not allocate, look up strings or use
// std::function: nodes are stored flat and each ticked node costs at most one virtual call.
//
// Runtime errors are reported through error(), which keeps the first one:
//  - fatal: a ParameterSource error or a NaN/inf parameter, a missing ParameterSource, an
//    exception thrown by a node or hook. The tick stops at once, the tree is halted (running
//    actions get OnHalted), Tick returns kFailure, and every later Tick returns kFailure without
//    ticking anything.
//  - node-level: a leaf reading an unset blackboard entry, or returning a status its kind may not
//    return (a condition returning RUNNING, ...). That node's result becomes kFailure and the tick
//    goes on with the usual semantics.
//
// Destroying an instance does not halt it (hooks may already be gone): call Halt() first if
// running actions must stop. Thread safety: none; one thread ticks an instance at a time. Many
// instances of one Tree may run concurrently on different threads.
#pragma once

#include <memory>

#include "core/bt/blackboard.h"
#include "core/bt/node_status.h"
#include "core/common/clock.h"
#include "core/common/status.h"

namespace btrl::bt {

class Host;
class ParameterSource;
class ActionObserver;
class StatusObserver;
class Tree;

namespace internal {
class Executor;
}  // namespace internal

// Per-episode wiring. All pointers are non-owning and must outlive the instance.
struct InstanceOptions {
  // The world leaf nodes registered with a host type act on; nullptr if none needs one.
  Host* host = nullptr;
  // Chooses the learnable values of parameterized actions when they start. Required when the tree
  // has a parameterized action and one starts.
  ParameterSource* params = nullptr;
  // Hears every action start and end; nullptr for none.
  ActionObserver* observer = nullptr;
  // Time for Timeout and Delay (and for nodes through NodeInit::clock()); nullptr: an internal
  // SteadyClock.
  const Clock* clock = nullptr;
};

class TreeInstance {
 public:
  ~TreeInstance();
  TreeInstance(const TreeInstance&) = delete;
  TreeInstance& operator=(const TreeInstance&) = delete;

  // One tick of the root: kRunning, kSuccess or kFailure.
  NodeStatus Tick();

  // Halts every running node (running stateful actions get OnHalted, observers OnActionEnd with
  // halted == true) and resets the tree to idle, as BT.CPP's haltTree.
  void Halt();

  // Reports every node status transition from now on to `observer` (BT.CPP's loggers attach the
  // same way); nullptr detaches. One observer at a time; it must outlive its attachment.
  void SetStatusObserver(StatusObserver* observer);

  // The last Tick's result; kIdle before the first tick and after Halt().
  NodeStatus status() const;

  // OK unless a runtime error happened (see above); the first error is kept.
  const Status& error() const;

  // The root blackboard.
  Blackboard& blackboard();
  const Blackboard& blackboard() const;

  // The tree this is an instance of (kept alive by the instance).
  const Tree& tree() const;

 private:
  friend class Tree;

  explicit TreeInstance(std::unique_ptr<internal::Executor> executor);

  std::unique_ptr<internal::Executor> executor_;
};

}  // namespace btrl::bt
