// Control nodes with BehaviorTree.CPP v4 semantics (without SKIPPED). Each returns early when a
// fatal error stops the tick (fatal_), so nothing runs after a failed parameter selection.
#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/executor.h"

namespace btrl::bt::internal {

// Sequence (stop_on == FAILURE) and Fallback (stop_on == SUCCESS). Ticks children in order from
// the one it stopped at: a child that does not stop it moves on to the next child in the same
// tick, RUNNING returns RUNNING (the next tick resumes there), `stop_on` resets all children and is
// returned. When every child has passed, resets them and returns the opposite of `stop_on`.
NodeStatus Executor::TickSequential(RtNode& n, NodeStatus stop_on) {
  n.status = NodeStatus::kRunning;
  while (n.idx < n.num_children) {
    const NodeStatus s = Tick(n.children[n.idx]);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) return s;
    if (s == stop_on) {
      ResetChildren(n);
      n.idx = 0;
      return s;
    }
    ++n.idx;
  }
  ResetChildren(n);
  n.idx = 0;
  return Opposite(stop_on);
}

// Like Sequence, but a FAILURE keeps its place (children from the failed one on are halted) so the
// next tick retries the failed child instead of starting over. As in BT.CPP v4, after a child that
// was idle succeeds within the tick, it returns RUNNING and continues with the next child on the
// next tick.
NodeStatus Executor::TickSequenceWithMemory(RtNode& n) {
  n.status = NodeStatus::kRunning;
  while (n.idx < n.num_children) {
    const int32_t child = n.children[n.idx];
    const NodeStatus prev = nodes_[child].status;
    const NodeStatus s = Tick(child);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) return s;
    if (s == NodeStatus::kFailure) {
      for (int32_t k = n.idx; k < n.num_children; ++k) HaltChild(n.children[k]);
      return s;
    }
    ++n.idx;
    if (prev == NodeStatus::kIdle && n.idx < n.num_children) return NodeStatus::kRunning;
  }
  ResetChildren(n);
  n.idx = 0;
  return NodeStatus::kSuccess;
}

// Halts every child but the running one (BT.CPP's haltChild on each sibling), so earlier children
// are re-evaluated from idle on the next tick.
void Executor::HaltReactiveSiblings(const RtNode& n, int32_t running) {
  for (int32_t k = 0; k < n.num_children; ++k) {
    if (k != running) HaltChild(n.children[k]);
  }
}

// ReactiveSequence (stop_on == FAILURE) and ReactiveFallback (stop_on == SUCCESS). Ticks every
// child from the first on every tick. A RUNNING child halts the others and returns RUNNING;
// `stop_on` resets all children (halting the running one) and is returned; when every child has
// passed, resets them and returns the opposite of `stop_on`.
NodeStatus Executor::TickReactive(RtNode& n, NodeStatus stop_on) {
  n.status = NodeStatus::kRunning;
  for (int32_t k = 0; k < n.num_children; ++k) {
    const NodeStatus s = Tick(n.children[k]);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) {
      HaltReactiveSiblings(n, k);
      return s;
    }
    if (s == stop_on) {
      ResetChildren(n);
      return s;
    }
  }
  ResetChildren(n);
  return Opposite(stop_on);
}

// Ticks every child that has not finished yet, each tick. Succeeds once success_count children
// succeeded; fails once failure_count failed or success became impossible; otherwise RUNNING.
// Finishing resets (halts) all children. Thresholds below zero count from the number of children
// (-1: all of them).
NodeStatus Executor::TickParallel(RtNode& n, int32_t i) {
  int success_count = 0;
  int failure_count = 0;
  if (!ReadArgs(n, i, &success_count, &failure_count)) {
    ResetChildren(n);
    n.idx = n.aux = 0;
    return NodeStatus::kFailure;
  }
  const int needed_successes = ParallelThreshold(success_count, n.num_children);
  const int needed_failures = ParallelThreshold(failure_count, n.num_children);
  n.status = NodeStatus::kRunning;
  for (int32_t k = 0; k < n.num_children; ++k) {
    const int32_t child = n.children[k];
    // A finished child keeps its result until the Parallel finishes (BT.CPP's completed_list_).
    if (!IsCompleted(nodes_[child].status)) {
      const NodeStatus s = Tick(child);
      if (fatal_) [[unlikely]] return NodeStatus::kFailure;
      if (s == NodeStatus::kSuccess) ++n.idx;
      if (s == NodeStatus::kFailure) ++n.aux;
    }
    NodeStatus result = NodeStatus::kRunning;
    if (n.idx >= needed_successes) {
      result = NodeStatus::kSuccess;
    } else if (n.num_children - n.aux < needed_successes || n.aux == needed_failures) {
      result = NodeStatus::kFailure;
    }
    if (result != NodeStatus::kRunning) {
      ResetChildren(n);
      n.idx = n.aux = 0;
      return result;
    }
  }
  return NodeStatus::kRunning;
}

}  // namespace btrl::bt::internal
