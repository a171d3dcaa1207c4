// Decorators with BehaviorTree.CPP v4 semantics. Timeout and Delay read the instance's Clock at each
// tick instead of running timer threads, so with a ManualClock they are exactly reproducible.
#include "core/bt/internal/executor.h"

namespace btrl::bt::internal {
namespace {

constexpr int64_t kMicrosPerMilli = 1000;

}  // namespace

// SUCCESS <-> FAILURE; RUNNING passes through. A finished child is reset.
NodeStatus Executor::TickInverter(RtNode& n) {
  n.status = NodeStatus::kRunning;
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (s == NodeStatus::kRunning) return s;
  HaltChild(child);
  return s == NodeStatus::kSuccess ? NodeStatus::kFailure : NodeStatus::kSuccess;
}

// ForceSuccess / ForceFailure: RUNNING passes through, any result becomes `result`.
NodeStatus Executor::TickForce(RtNode& n, NodeStatus result) {
  n.status = NodeStatus::kRunning;
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (s == NodeStatus::kRunning) return s;
  HaltChild(child);
  return result;
}

// Re-runs a failing child up to num_attempts times (-1: forever) and succeeds on its first success.
// As in BT.CPP v4, after a child that was idle fails within the tick, it returns RUNNING and
// retries on the next tick, so a child that fails instantly cannot spin inside one tick.
NodeStatus Executor::TickRetry(RtNode& n, int32_t i) {
  int attempts = 0;
  int unused = 0;
  if (!ReadArgs(n, i, &attempts, &unused)) {
    HaltChild(n.children[0]);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  n.status = NodeStatus::kRunning;
  const int32_t child = n.children[0];
  bool again = n.idx < attempts || attempts == -1;
  while (again) {
    const NodeStatus prev = nodes_[child].status;
    const NodeStatus s = Tick(child);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) return s;
    HaltChild(child);
    if (s == NodeStatus::kSuccess) {
      n.idx = 0;
      return s;
    }
    ++n.idx;
    again = n.idx < attempts || attempts == -1;
    if (prev == NodeStatus::kIdle && again) return NodeStatus::kRunning;
  }
  n.idx = 0;
  return NodeStatus::kFailure;
}

// Runs a succeeding child num_cycles times (-1: forever) and fails on its first failure; yields
// after an instantaneous success like RetryUntilSuccessful.
NodeStatus Executor::TickRepeat(RtNode& n, int32_t i) {
  int cycles = 0;
  int unused = 0;
  if (!ReadArgs(n, i, &cycles, &unused)) {
    HaltChild(n.children[0]);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  n.status = NodeStatus::kRunning;
  const int32_t child = n.children[0];
  bool again = n.idx < cycles || cycles == -1;
  while (again) {
    const NodeStatus prev = nodes_[child].status;
    const NodeStatus s = Tick(child);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) return s;
    HaltChild(child);
    if (s == NodeStatus::kFailure) {
      n.idx = 0;
      return s;
    }
    ++n.idx;
    again = n.idx < cycles || cycles == -1;
    if (prev == NodeStatus::kIdle && again) return NodeStatus::kRunning;
  }
  n.idx = 0;
  return NodeStatus::kSuccess;
}

// SUCCESS becomes RUNNING (the child restarts next tick); FAILURE fails.
NodeStatus Executor::TickKeepRunningUntilFailure(RtNode& n) {
  n.status = NodeStatus::kRunning;
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (s == NodeStatus::kRunning) return s;
  HaltChild(child);
  return s == NodeStatus::kSuccess ? NodeStatus::kRunning : NodeStatus::kFailure;
}

// Starts a timer on the tick that finds it idle. On a later tick at which msec have elapsed and the
// child is still running, halts the child and fails without ticking it. msec == 0: no timeout.
NodeStatus Executor::TickTimeout(RtNode& n, int32_t i) {
  int msec = 0;
  int unused = 0;
  const int32_t child = n.children[0];
  if (!ReadArgs(n, i, &msec, &unused)) {
    HaltChild(child);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  const int64_t now = clock_->NowMicros();
  if (n.idx == 0) {
    n.idx = 1;
    n.t0 = now;
  }
  n.status = NodeStatus::kRunning;
  if (msec > 0 && now - n.t0 >= msec * kMicrosPerMilli) {
    HaltChild(child);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  const NodeStatus s = Tick(child);
  if (IsCompleted(s)) {
    HaltChild(child);
    n.idx = 0;
  }
  return s;
}

// Returns RUNNING until delay_msec have elapsed since the tick that found it idle, then ticks the
// child (in that same tick) and passes its result through. delay_msec == 0 ticks the child at once.
NodeStatus Executor::TickDelay(RtNode& n, int32_t i) {
  int msec = 0;
  int unused = 0;
  const int32_t child = n.children[0];
  if (!ReadArgs(n, i, &msec, &unused)) {
    HaltChild(child);
    n.idx = 0;
    return NodeStatus::kFailure;
  }
  const int64_t now = clock_->NowMicros();
  if (n.idx == 0) {
    n.idx = 1;
    n.t0 = now;
  }
  n.status = NodeStatus::kRunning;
  if (now - n.t0 < msec * kMicrosPerMilli) return NodeStatus::kRunning;
  const NodeStatus s = Tick(child);
  if (IsCompleted(s)) {
    HaltChild(child);
    n.idx = 0;
  }
  return s;
}

// The wrapper of an inlined SubTree: passes its child's result through, resetting it when done.
NodeStatus Executor::TickSubTree(RtNode& n) {
  n.status = NodeStatus::kRunning;
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  if (IsCompleted(s)) HaltChild(child);
  return s;
}

}  // namespace btrl::bt::internal
