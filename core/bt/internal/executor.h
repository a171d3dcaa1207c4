// Executor: the engine behind a TreeInstance. It holds one flat RtNode per node of the compiled
// tree (pre-order, so a node's state sits next to its parent's), the leaf objects, the blackboard
// slots and the learnable values, and ticks and halts them with BehaviorTree.CPP v4 semantics.
// Leaves and halting live in executor.cc, control nodes in control_nodes.cc, decorators in
// decorator_nodes.cc. Internal to btrl_bt.
//
// Thread safety: none (see TreeInstance).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string_view>
#include <vector>

#include "core/bt/action_observer.h"
#include "core/bt/blackboard.h"
#include "core/bt/host.h"
#include "core/bt/leaf_node.h"
#include "core/bt/node_init.h"
#include "core/bt/parameter_source.h"
#include "core/bt/port_handles.h"
#include "core/bt/status_observer.h"
#include "core/bt/tree.h"
#include "core/bt/internal/compiled_tree.h"
#include "core/common/clock.h"
#include "core/common/status.h"

namespace btrl::bt::internal {

// Identifies a node to the port handles it handed out (for error reports).
class NodeContext {
 public:
  Executor* executor = nullptr;
  int node = -1;
};

// SUCCESS <-> FAILURE.
inline NodeStatus Opposite(NodeStatus s) {
  return s == NodeStatus::kSuccess ? NodeStatus::kFailure : NodeStatus::kSuccess;
}

// The flags handles of literals and learnables point at.
extern const bool kAlwaysSet;

// The mutable state of one node. Fields are reused by kind:
//   idx: current child (Sequence*, Fallback), successes (Parallel), attempts (Retry),
//        cycles (Repeat), 1 while started (Timeout, Delay)
//   aux: failures (Parallel)
//   t0:  start time in microseconds (Timeout, Delay)
struct RtNode {
  NodeKind kind = NodeKind::kSequence;
  NodeKind dispatch = NodeKind::kSequence;  // kind, or kConditioned when cond >= 0
  NodeStatus status = NodeStatus::kIdle;
  bool dynamic_args = false;  // built-in arguments come from the blackboard: check them per tick
  int32_t num_children = 0;
  const int32_t* children = nullptr;
  int32_t idx = 0;
  int32_t aux = 0;
  int32_t an_index = 0;
  int32_t cond = -1;  // CompiledNode::conditions: -1 for nodes without _failureIf ... _post
  // Start time in microseconds (Timeout, Delay, Sleep); the entry sequence number last seen
  // (WasEntryUpdated, SkipUnlessUpdated, WaitValueUpdate); RunOnce: 0, else 1 + its result.
  // Not reset by a halt.
  int64_t t0 = 0;
  LeafNode* leaf = nullptr;
  Input<int> arg0;  // Parallel success_count, num_attempts, num_cycles, msec, delay_msec
  Input<int> arg1;  // Parallel failure_count
};

class Executor {
 public:
  static StatusOr<std::unique_ptr<Executor>> Create(std::shared_ptr<const Tree> tree,
                                                    const InstanceOptions& opts);

  NodeStatus TickRoot();
  void HaltRoot();
  NodeStatus status() const { return status_; }
  const Status& error() const { return error_; }
  Blackboard& blackboard() { return blackboard_; }
  const Blackboard& blackboard() const { return blackboard_; }
  const Tree& tree() const { return *tree_; }

  void SetStatusObserver(StatusObserver* observer) { status_observer_ = observer; }

  // For ControlNode / DecoratorNode (parent_node.h): the children of user node `parent`.
  int ChildCount(int32_t parent) const { return nodes_[parent].num_children; }
  NodeStatus TickChildOf(int32_t parent, int k);
  NodeStatus ChildStatusOf(int32_t parent, int k) const;
  void HaltChildOf(int32_t parent, int k);
  void HaltChildrenOf(int32_t parent) { ResetChildren(nodes_[parent]); }

  // For NodeInit and the port handles.
  PortAccess Bind(int node, std::string_view port, const ValueType& type, bool write);
  void OnUnsetRead(int node, int port);
  const CompiledNode& def(int node) const { return ct_.nodes[node]; }
  const Clock& clock() const { return *clock_; }

 private:
  Executor(std::shared_ptr<const Tree> tree, const InstanceOptions& opts);
  Status Build();

  // executor.cc: dispatch, leaves, halting, errors.
  NodeStatus Tick(int32_t i);
  NodeStatus Dispatch(RtNode& n, int32_t i, NodeKind kind);
  // A node with scripted pre/post conditions (BT.CPP's checkPreConditions / checkPostConditions).
  NodeStatus TickConditioned(RtNode& n, int32_t i);
  // Runs script `k` for node i; false (and an error recorded) when it fails.
  bool RunScript(int32_t i, int32_t k, ScriptValue* result);
  // As RunScript, then the value as a condition.
  bool ScriptIsTrue(int32_t i, int32_t k, bool* truth);
  void HaltNode(int32_t i);
  // BT.CPP's haltChild: halt it if running, then mark it idle.
  void HaltChild(int32_t i);
  void ResetChildren(const RtNode& n);
  NodeStatus TickCondition(RtNode& n, int32_t i);
  NodeStatus TickSyncAction(RtNode& n, int32_t i);
  NodeStatus TickStatefulAction(RtNode& n, int32_t i);
  NodeStatus TickConstant(int32_t i, NodeStatus result);
  NodeStatus TickUserParent(RtNode& n, int32_t i);
  bool ChildIndexOk(int32_t parent, int k, const char* call);
  // Selects parameters and notifies the observer; false when the tick must stop.
  bool StartAction(int32_t i);
  void EndAction(int32_t i, NodeStatus result, bool halted);
  std::span<double> Theta(int32_t i);
  NodeStatus LeafFault(int32_t i, NodeStatus returned, const char* callback);
  // Reads the built-in's integer arguments; false (node fails) when unset or invalid.
  bool ReadArgs(RtNode& n, int32_t i, int* a0, int* a1);
  void SafeHalt();
  // Every status write goes through here, so a StatusObserver hears each transition.
  [[gnu::always_inline]] void SetStatus(RtNode& n, NodeStatus s) {
    if (status_observer_ != nullptr && n.status != s) [[unlikely]] ReportStatus(n, s);
    n.status = s;
  }
  // Out of line and cold: the tick path only pays the test in SetStatus.
  [[gnu::cold, gnu::noinline]] void ReportStatus(const RtNode& n, NodeStatus s);
  void RecordError(Status s);
  void Fail(Status s);  // fatal: the tick stops
  std::string Describe(int32_t i) const;

  // script_nodes.cc: Script, ScriptCondition, SetBlackboard, UnsetBlackboard, Sleep,
  // WasEntryUpdated, Precondition, Loop*, SkipUnlessUpdated, WaitValueUpdate, RunOnce.
  NodeStatus TickScript(int32_t i);
  NodeStatus TickScriptCondition(int32_t i);
  NodeStatus TickSetBlackboard(int32_t i);
  NodeStatus TickUnsetBlackboard(int32_t i);
  NodeStatus TickSleep(RtNode& n, int32_t i);
  NodeStatus TickWasEntryUpdated(RtNode& n, int32_t i);
  NodeStatus TickPrecondition(RtNode& n, int32_t i);
  NodeStatus TickQueueLoop(RtNode& n, int32_t i);
  NodeStatus TickEntryUpdated(RtNode& n, int32_t i, NodeStatus if_not_updated);
  NodeStatus TickRunOnce(RtNode& n, int32_t i);
  // True when entry `slot` was written since node n last looked (and remembers it).
  bool EntryUpdated(RtNode& n, int32_t slot);
  ScriptEnv Env() { return ScriptEnv{slots_.data(), &declared_, nullptr, &ct_.enums}; }

  // control_nodes.cc
  NodeStatus TickSequential(RtNode& n, NodeStatus stop_on);  // Sequence, Fallback
  NodeStatus TickAsync(RtNode& n, NodeStatus stop_on);       // AsyncSequence, AsyncFallback
  NodeStatus TickParallelAll(RtNode& n, int32_t i);
  NodeStatus TickIfThenElse(RtNode& n);
  NodeStatus TickWhileDoElse(RtNode& n);
  NodeStatus TickTryCatch(RtNode& n);
  NodeStatus TickSwitch(RtNode& n, int32_t i);
  void HaltTryCatch(RtNode& n, int32_t i);
  NodeStatus TickSequenceWithMemory(RtNode& n);
  NodeStatus TickReactive(RtNode& n, NodeStatus stop_on);  // ReactiveSequence, ReactiveFallback
  NodeStatus TickParallel(RtNode& n, int32_t i);
  void HaltReactiveSiblings(const RtNode& n, int32_t running);

  // decorator_nodes.cc
  // Inverter, ForceSuccess, ForceFailure, KeepRunningUntilFailure.
  NodeStatus TickMapped(RtNode& n, NodeStatus on_success, NodeStatus on_failure);
  NodeStatus TickLoop(RtNode& n, int32_t i, NodeStatus finish);  // RetryUntilSuccessful, Repeat
  int64_t StartTimer(RtNode& n, int32_t i, int* msec);
  NodeStatus TickTimedChild(RtNode& n);
  NodeStatus TickTimeout(RtNode& n, int32_t i);
  NodeStatus TickDelay(RtNode& n, int32_t i);
  NodeStatus TickSubTree(RtNode& n);

  std::shared_ptr<const Tree> tree_;
  const CompiledTree& ct_;
  Host* host_;
  ParameterSource* params_;
  ActionObserver* observer_;
  StatusObserver* status_observer_ = nullptr;
  SteadyClock own_clock_;
  const Clock* clock_;

  std::vector<RtNode> nodes_;
  std::vector<Slot> slots_;
  std::vector<uint8_t> declared_;  // per slot: a port or := names it (ScriptEnv::declared)
  std::vector<double> learn_;
  std::vector<NodeContext> contexts_;
  Blackboard blackboard_;

  NodeStatus status_ = NodeStatus::kIdle;
  bool fatal_ = false;         // a fatal error happened: ticks stop
  bool pending_fail_ = false;  // the leaf being ticked read an unset entry
  int32_t current_ = 0;        // the node being ticked (for exception reports)
  Status error_;
  Status init_error_;          // a NodeInit misuse during Build()

  // Declared last so the leaves are destroyed first, while everything their handles reach lives.
  std::vector<std::unique_ptr<LeafNode>> leaves_;
};

}  // namespace btrl::bt::internal
