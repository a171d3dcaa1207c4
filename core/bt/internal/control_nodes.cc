// Control nodes with BehaviorTree.CPP v4 semantics. A SKIPPED child is passed over (it counts
// neither as a success nor as a failure); a control whose children were all skipped is skipped.
// Each returns early when a fatal error stops the tick (fatal_), so nothing runs after a failed
// parameter selection.
#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/executor.h"

namespace btrl::bt::internal {
namespace {

// When a control node has passed all its children, those that ran are SUCCESS / FAILURE and the
// skipped ones IDLE: so "all idle" means "all skipped", found without counting on every tick.
bool AllIdleChildren(const std::vector<RtNode>& nodes, const RtNode& n) {
  for (int32_t k = 0; k < n.num_children; ++k) {
    if (nodes[n.children[k]].status != NodeStatus::kIdle) return false;
  }
  return true;
}

}  // namespace


// Sequence (stop_on == FAILURE) and Fallback (stop_on == SUCCESS). Ticks children in order from
// the one it stopped at: a child that does not stop it moves on to the next child in the same
// tick, RUNNING returns RUNNING (the next tick resumes there), `stop_on` resets all children and is
// returned. When every child has passed, resets them and returns the opposite of `stop_on`.
NodeStatus Executor::TickSequential(RtNode& n, NodeStatus stop_on) {
  SetStatus(n, NodeStatus::kRunning);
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
  const bool all_skipped = AllIdleChildren(nodes_, n);
  ResetChildren(n);
  n.idx = 0;
  return all_skipped ? NodeStatus::kSkipped : Opposite(stop_on);
}

// AsyncSequence (stop_on == FAILURE) and AsyncFallback (stop_on == SUCCESS): Sequence / Fallback
// that, after a child that was idle passes within the tick, return RUNNING and go on with the
// next child at the next tick (BT.CPP's asynch_ mode), so a long list of instantaneous children
// does not run in one tick.
NodeStatus Executor::TickAsync(RtNode& n, NodeStatus stop_on) {
  SetStatus(n, NodeStatus::kRunning);
  while (n.idx < n.num_children) {
    const int32_t child = n.children[n.idx];
    const NodeStatus prev = nodes_[child].status;
    const NodeStatus s = Tick(child);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (s == NodeStatus::kRunning) return s;
    if (s == stop_on) {
      ResetChildren(n);
      n.idx = n.aux = 0;
      return s;
    }
    ++n.idx;
    if (s == NodeStatus::kSkipped) {
      ++n.aux;
    } else if (prev == NodeStatus::kIdle && n.idx < n.num_children) {
      return NodeStatus::kRunning;
    }
  }
  const bool all_skipped = n.aux == n.num_children;
  ResetChildren(n);
  n.idx = n.aux = 0;
  return all_skipped ? NodeStatus::kSkipped : Opposite(stop_on);
}

// Like Sequence, but a FAILURE keeps its place (children from the failed one on are halted) so the
// next tick retries the failed child instead of starting over. As in BT.CPP v4, after a child that
// was idle succeeds within the tick, it returns RUNNING and continues with the next child on the
// next tick.
NodeStatus Executor::TickSequenceWithMemory(RtNode& n) {
  SetStatus(n, NodeStatus::kRunning);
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
  SetStatus(n, NodeStatus::kRunning);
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
  const bool all_skipped = AllIdleChildren(nodes_, n);
  ResetChildren(n);
  return all_skipped ? NodeStatus::kSkipped : Opposite(stop_on);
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
  SetStatus(n, NodeStatus::kRunning);
  int32_t skipped = 0;
  for (int32_t k = 0; k < n.num_children; ++k) {
    const int32_t child = n.children[k];
    // A finished child keeps its result until the Parallel finishes (BT.CPP's completed_list_).
    if (!IsCompleted(nodes_[child].status)) {
      const NodeStatus s = Tick(child);
      if (fatal_) [[unlikely]] return NodeStatus::kFailure;
      if (s == NodeStatus::kSuccess) ++n.idx;
      if (s == NodeStatus::kFailure) ++n.aux;
      skipped += s == NodeStatus::kSkipped;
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
  return skipped == n.num_children ? NodeStatus::kSkipped : NodeStatus::kRunning;
}

// ParallelAll: ticks every child that has not finished, each tick, until all have finished; then
// fails when at least max_failures of them failed (negative: children + value + 1), else succeeds.
NodeStatus Executor::TickParallelAll(RtNode& n, int32_t i) {
  int max_failures = 1;
  int unused = 0;
  if (!ReadArgs(n, i, &max_failures, &unused)) {
    ResetChildren(n);
    n.aux = 0;
    return NodeStatus::kFailure;
  }
  const int threshold = ParallelThreshold(max_failures, n.num_children);
  SetStatus(n, NodeStatus::kRunning);
  int32_t skipped = 0;
  int32_t completed = 0;
  for (int32_t k = 0; k < n.num_children; ++k) {
    const int32_t child = n.children[k];
    if (IsCompleted(nodes_[child].status)) {
      ++completed;
      continue;
    }
    const NodeStatus s = Tick(child);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (IsCompleted(s)) ++completed;
    if (s == NodeStatus::kFailure) ++n.aux;
    if (s == NodeStatus::kSkipped) ++skipped;
  }
  if (skipped == n.num_children) return NodeStatus::kSkipped;
  if (skipped + completed < n.num_children) return NodeStatus::kRunning;
  const NodeStatus result = n.aux >= threshold ? NodeStatus::kFailure : NodeStatus::kSuccess;
  ResetChildren(n);
  n.aux = 0;
  return result;
}

// IfThenElse: ticks the first child (the condition) until it finishes; SUCCESS runs the second,
// FAILURE the third (or fails when there is none). The branch's result is returned; the condition
// is not re-evaluated while the branch runs.
NodeStatus Executor::TickIfThenElse(RtNode& n) {
  SetStatus(n, NodeStatus::kRunning);
  if (n.idx == 0) {
    const NodeStatus c = Tick(n.children[0]);
    if (fatal_) [[unlikely]] return NodeStatus::kFailure;
    if (c == NodeStatus::kRunning) return c;
    if (c == NodeStatus::kSuccess) {
      n.idx = 1;
    } else if (c == NodeStatus::kFailure) {
      if (n.num_children < 3) {
        ResetChildren(n);
        return c;
      }
      n.idx = 2;
    } else {
      return c;  // skipped
    }
  }
  const NodeStatus s = Tick(n.children[n.idx]);
  if (fatal_) [[unlikely]] return NodeStatus::kFailure;
  if (s == NodeStatus::kRunning) return s;
  ResetChildren(n);
  n.idx = 0;
  return s;
}

// WhileDoElse: the reactive IfThenElse. The condition is ticked on every tick; when its result
// changes, the branch that was running is halted.
NodeStatus Executor::TickWhileDoElse(RtNode& n) {
  SetStatus(n, NodeStatus::kRunning);
  const NodeStatus c = Tick(n.children[0]);
  if (fatal_) [[unlikely]] return NodeStatus::kFailure;
  if (c == NodeStatus::kRunning || c == NodeStatus::kSkipped) return c;
  NodeStatus s;
  if (c == NodeStatus::kSuccess) {
    if (n.num_children == 3) HaltChild(n.children[2]);
    s = Tick(n.children[1]);
  } else if (n.num_children == 3) {
    HaltChild(n.children[1]);
    s = Tick(n.children[2]);
  } else {
    s = NodeStatus::kFailure;
  }
  if (fatal_) [[unlikely]] return NodeStatus::kFailure;
  if (s == NodeStatus::kRunning) return s;
  ResetChildren(n);
  return s;
}

// TryCatch: the children but the last form a sequence (the try block, resumed where it is
// running); when one of them fails, the try block is halted and the last child (the catch block)
// runs to completion, after which TryCatch fails. aux == 1 while in the catch block.
NodeStatus Executor::TickTryCatch(RtNode& n) {
  SetStatus(n, NodeStatus::kRunning);
  const int32_t tries = n.num_children - 1;
  if (n.aux == 0) {
    while (n.idx < tries) {
      const NodeStatus s = Tick(n.children[n.idx]);
      if (fatal_) [[unlikely]] return NodeStatus::kFailure;
      if (s == NodeStatus::kRunning) return s;
      if (s == NodeStatus::kFailure) {
        for (int32_t k = 0; k < tries; ++k) HaltChild(n.children[k]);
        n.aux = 1;
        break;
      }
      ++n.idx;
    }
    if (n.aux == 0) {
      ResetChildren(n);
      n.idx = 0;
      return NodeStatus::kSuccess;
    }
  }
  const NodeStatus s = Tick(n.children[tries]);
  if (fatal_) [[unlikely]] return NodeStatus::kFailure;
  if (s == NodeStatus::kRunning) return s;
  ResetChildren(n);
  n.idx = n.aux = 0;
  return NodeStatus::kFailure;
}

// catch_on_halt: halting TryCatch while its try block runs runs the catch block once (a catch
// child still running after that tick is halted).
void Executor::HaltTryCatch(RtNode& n, int32_t i) {
  if (ct_.nodes[i].param == 0 || n.aux != 0 || n.status != NodeStatus::kRunning) return;
  const int32_t tries = n.num_children - 1;
  for (int32_t k = 0; k < tries; ++k) HaltChild(n.children[k]);
  Tick(n.children[tries]);
  HaltChild(n.children[tries]);
}

namespace {

// A value as a number: a registered enum name stands for its value (BT.CPP's Switch compares
// "RED" with an entry holding RED's value).
StatusOr<PortValue> AsNumber(const ScriptValue& v, const EnumTable& enums) {
  if (v.type == ScriptValue::Type::kString) {
    if (auto it = enums.find(v.text); it != enums.end()) return PortValue(double(it->second));
  }
  return ScriptToPort(v, PortType::kDouble);
}

// BT.CPP's CheckStringEquality: the same text, or the same number (enum names included).
bool SameValue(const ScriptValue& a, const std::string& b, const EnumTable& enums) {
  if (a.type == ScriptValue::Type::kString && a.text == b) return true;
  const ScriptValue bs = ScriptValue::String(b);
  auto an = AsNumber(a, enums);
  auto bn = AsNumber(bs, enums);
  if (an.ok() && bn.ok()) return std::get<double>(*an) == std::get<double>(*bn);
  auto as = ScriptToPort(a, PortType::kString);
  return as.ok() && std::get<std::string>(*as) == b;
}

}  // namespace

// SwitchN: ticks the child of the first case_k equal to `variable` (compared as text, or as
// numbers when both are numbers or registered enum names), else the last child (default). Reactive: the variable is read
// every tick, and a running child of another case is halted. An unset variable selects default.
NodeStatus Executor::TickSwitch(RtNode& n, int32_t i) {
  const CompiledNode& d = ct_.nodes[i];
  int32_t match = n.num_children - 1;
  ScriptValue var;
  bool have_var = true;
  if (d.slots[0] >= 0) {
    const Slot& v = slots_[d.slots[0]];
    have_var = v.set;
    if (have_var) var = PortToScript(v.value);
  } else {
    var = ScriptValue::String(d.texts[0]);
  }
  if (have_var) {
    for (size_t k = 1; k < d.slots.size(); ++k) {
      std::string text = d.texts[k];
      if (d.slots[k] >= 0) {
        const Slot& c = slots_[d.slots[k]];
        if (!c.set) continue;
        auto t = ScriptToPort(PortToScript(c.value), PortType::kString);
        if (!t.ok()) continue;
        text = std::get<std::string>(*t);
      }
      if (SameValue(var, text, ct_.enums)) {
        match = static_cast<int32_t>(k) - 1;
        break;
      }
    }
  }
  if (n.idx > 0 && n.idx - 1 != match) HaltChild(n.children[n.idx - 1]);
  SetStatus(n, NodeStatus::kRunning);
  const NodeStatus s = Tick(n.children[match]);
  if (fatal_) [[unlikely]] return NodeStatus::kFailure;
  if (s == NodeStatus::kRunning) {
    n.idx = match + 1;
  } else {
    ResetChildren(n);
    n.idx = 0;
  }
  return s;
}

}  // namespace btrl::bt::internal
