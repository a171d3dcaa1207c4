// Decorators with BehaviorTree.CPP v4 semantics. Timeout and Delay read the instance's Clock at each
// tick instead of running timer threads, so with a ManualClock they are exactly reproducible.
#include "core/bt/internal/executor.h"

namespace btrl::bt::internal {
namespace {

constexpr int64_t kMicrosPerMilli = 1000;

}  // namespace

// Inverter (FAILURE, SUCCESS), ForceSuccess (SUCCESS, SUCCESS), ForceFailure (FAILURE, FAILURE) and
// KeepRunningUntilFailure (RUNNING, FAILURE): RUNNING passes through; a finished child is reset
// and its SUCCESS / FAILURE becomes `on_success` / `on_failure`.
NodeStatus Executor::TickMapped(RtNode& n, NodeStatus on_success, NodeStatus on_failure) {
  SetStatus(n, NodeStatus::kRunning);
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (s == NodeStatus::kRunning || s == NodeStatus::kSkipped) return s;
  HaltChild(child);
  return s == NodeStatus::kSuccess ? on_success : on_failure;
}

// RetryUntilSuccessful (finish == SUCCESS: re-runs a failing child up to num_attempts times) and
// Repeat (finish == FAILURE: re-runs a succeeding child num_cycles times); -1 loops forever. The
// child returning `finish` ends the loop with that result; running out of runs returns the
// opposite. As in BT.CPP v4, after a child that was idle completes within the tick, the loop
// returns RUNNING and goes on at the next tick, so an instantaneous child cannot spin in one tick.
NodeStatus Executor::TickLoop(RtNode& n, int32_t i, NodeStatus finish) {
  int runs = 0;
  int unused = 0;
  const int32_t child = n.children[0];
  if (!ReadArgs(n, i, &runs, &unused)) {
    HaltChild(child);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  SetStatus(n, NodeStatus::kRunning);
  bool again = n.idx < runs || runs == -1;
  while (again) {
    const NodeStatus prev = nodes_[child].status;
    const NodeStatus s = Tick(child);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) return s;
    if (s == NodeStatus::kSkipped) return s;  // the count is kept (BT.CPP)
    HaltChild(child);
    if (s == finish) {
      n.idx = 0;
      return s;
    }
    ++n.idx;
    again = n.idx < runs || runs == -1;
    if (prev == NodeStatus::kIdle && again) return NodeStatus::kRunning;
  }
  n.idx = 0;
  return Opposite(finish);
}

// Reads the duration argument of Timeout / Delay and starts the timer on the tick that finds the
// node idle; returns the elapsed time in microseconds, or -1 (the node fails) when the argument is
// unset or invalid.
int64_t Executor::StartTimer(RtNode& n, int32_t i, int* msec) {
  int unused = 0;
  if (!ReadArgs(n, i, msec, &unused)) {
    HaltChild(n.children[0]);
    n.idx = 0;
    return -1;
  }
  const int64_t now = clock_->NowMicros();
  if (n.idx == 0) {
    n.idx = 1;
    n.t0 = now;
  }
  SetStatus(n, NodeStatus::kRunning);
  return now - n.t0;
}

// Passes the child's result through; a finished child is reset and the timer stops.
NodeStatus Executor::TickTimedChild(RtNode& n) {
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (IsCompleted(s)) {
    HaltChild(child);
    n.idx = 0;
  }
  return s;
}

// Starts a timer on the tick that finds it idle. On a later tick at which msec have elapsed and the
// child is still running, halts the child and fails without ticking it. msec == 0: no timeout.
NodeStatus Executor::TickTimeout(RtNode& n, int32_t i) {
  int msec = 0;
  const int64_t elapsed = StartTimer(n, i, &msec);
  if (elapsed < 0) return NodeStatus::kFailure;
  if (msec > 0 && elapsed >= msec * kMicrosPerMilli) {
    HaltChild(n.children[0]);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  return TickTimedChild(n);
}

// Returns RUNNING until delay_msec have elapsed since the tick that found it idle, then ticks the
// child (in that same tick) and passes its result through. delay_msec == 0 ticks the child at once.
NodeStatus Executor::TickDelay(RtNode& n, int32_t i) {
  int msec = 0;
  const int64_t elapsed = StartTimer(n, i, &msec);
  if (elapsed < 0) return NodeStatus::kFailure;
  if (elapsed < msec * kMicrosPerMilli) return NodeStatus::kRunning;
  return TickTimedChild(n);
}

// The wrapper of an inlined SubTree: passes its child's result through, resetting it when done.
NodeStatus Executor::TickSubTree(RtNode& n) {
  SetStatus(n, NodeStatus::kRunning);
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (IsCompleted(s)) HaltChild(child);
  return s;
}

}  // namespace btrl::bt::internal
