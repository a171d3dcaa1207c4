// The scripting and blackboard built-ins of BehaviorTree.CPP v4: Script, ScriptCondition,
// SetBlackboard, UnsetBlackboard, Sleep, WasEntryUpdated, and the decorators Precondition, RunOnce,
// LoopInt / LoopBool / LoopDouble / LoopString, SkipUnlessUpdated and WaitValueUpdate. Scripts
// were compiled at load time; here they are only evaluated.
#include <cmath>

#include "core/bt/internal/executor.h"

namespace btrl::bt::internal {
namespace {

constexpr int64_t kMicrosPerMilli = 1000;

}  // namespace

// Script: runs `code`; SUCCESS, or FAILURE when the script fails (the reason is in error()).
NodeStatus Executor::TickScript(int32_t i) {
  if (observer_ != nullptr && !StartAction(i)) return NodeStatus::kFailure;
  ScriptValue ignored;
  const NodeStatus s =
      RunScript(i, ct_.nodes[i].script, &ignored) ? NodeStatus::kSuccess : NodeStatus::kFailure;
  if (observer_ != nullptr) EndAction(i, s, /*halted=*/false);
  return s;
}

// ScriptCondition: SUCCESS when `code` evaluates to true.
NodeStatus Executor::TickScriptCondition(int32_t i) {
  bool truth = false;
  if (!ScriptIsTrue(i, ct_.nodes[i].script, &truth)) return NodeStatus::kFailure;
  return truth ? NodeStatus::kSuccess : NodeStatus::kFailure;
}

// SetBlackboard: writes `value` (a literal converted at load time, or a copy of another entry,
// converted to this entry's type) to `output_key`.
NodeStatus Executor::TickSetBlackboard(int32_t i) {
  const CompiledNode& d = ct_.nodes[i];
  if (observer_ != nullptr && !StartAction(i)) return NodeStatus::kFailure;
  Slot& to = slots_[d.slots[0]];
  NodeStatus result = NodeStatus::kSuccess;
  if (d.slots[1] < 0) {
    to.value = d.values[0];
  } else {
    const Slot& from = slots_[d.slots[1]];
    if (!from.set) {
      RecordError(FailedPreconditionError(Describe(i) + ": value reads blackboard entry '" +
                                          ct_.slots[d.slots[1]].key + "', which is not set"));
      result = NodeStatus::kFailure;
    } else if (ValueTypeOfValue(from.value) == ValueTypeOfValue(to.value)) {
      to.value = from.value;
    } else {
      auto v = ScriptToPortLike(PortToScript(from.value), to.value, &ct_.enums);
      if (v.ok()) {
        to.value = std::move(v).value();
      } else {
        RecordError(InvalidArgumentError(Describe(i) + ": cannot copy '" +
                                         ct_.slots[d.slots[1]].key + "' to '" +
                                         ct_.slots[d.slots[0]].key + "': " + v.status().message()));
        result = NodeStatus::kFailure;
      }
    }
  }
  if (result == NodeStatus::kSuccess) {
    to.set = true;
    ++to.seq;
  }
  if (observer_ != nullptr) EndAction(i, result, /*halted=*/false);
  return result;
}

// UnsetBlackboard: the entry becomes unset (as if removed); SUCCESS.
NodeStatus Executor::TickUnsetBlackboard(int32_t i) {
  if (observer_ != nullptr && !StartAction(i)) return NodeStatus::kFailure;
  slots_[ct_.nodes[i].slots[0]].set = false;
  if (observer_ != nullptr) EndAction(i, NodeStatus::kSuccess, /*halted=*/false);
  return NodeStatus::kSuccess;
}

// Sleep: RUNNING until msec have passed since the tick that found it idle, then SUCCESS
// (msec == 0: SUCCESS at once). The instance's Clock measures the time.
NodeStatus Executor::TickSleep(RtNode& n, int32_t i) {
  const int64_t now = clock_->NowMicros();
  if (n.status != NodeStatus::kRunning) {
    int msec = 0;
    int unused = 0;
    if (!ReadArgs(n, i, &msec, &unused)) return NodeStatus::kFailure;
    if (msec <= 0) return NodeStatus::kSuccess;
    n.t0 = now;
    n.idx = msec;
    return NodeStatus::kRunning;
  }
  return now - n.t0 >= n.idx * kMicrosPerMilli ? NodeStatus::kSuccess : NodeStatus::kRunning;
}

bool Executor::EntryUpdated(RtNode& n, int32_t slot) {
  const Slot& e = slots_[slot];
  if (!e.set) return false;  // the entry does not exist (never written, or unset)
  const int64_t seen = n.t0;
  n.t0 = e.seq;
  return seen != static_cast<int64_t>(e.seq);
}

// WasEntryUpdated: SUCCESS when the entry was written since this node last looked.
NodeStatus Executor::TickWasEntryUpdated(RtNode& n, int32_t i) {
  return EntryUpdated(n, ct_.nodes[i].slots[0]) ? NodeStatus::kSuccess : NodeStatus::kFailure;
}

// SkipUnlessUpdated (if_not_updated == SKIPPED) and WaitValueUpdate (RUNNING): tick the child
// only when the entry was written since the last look; a running child is ticked regardless.
NodeStatus Executor::TickEntryUpdated(RtNode& n, int32_t i, NodeStatus if_not_updated) {
  const int32_t child = n.children[0];
  if (n.idx == 0 && !EntryUpdated(n, ct_.nodes[i].slots[0])) return if_not_updated;
  SetStatus(n, NodeStatus::kRunning);
  const NodeStatus s = Tick(child);
  n.idx = s == NodeStatus::kRunning ? 1 : 0;
  if (IsCompleted(s)) HaltChild(child);
  return s;
}

// Precondition: ticks the child when the `if` script is true (checked when the child is not
// running), else returns `else` (FAILURE by default).
NodeStatus Executor::TickPrecondition(RtNode& n, int32_t i) {
  const CompiledNode& d = ct_.nodes[i];
  const int32_t child = n.children[0];
  if (n.idx == 0) {
    bool truth = false;
    if (!ScriptIsTrue(i, d.script, &truth)) return NodeStatus::kFailure;
    if (!truth) return static_cast<NodeStatus>(d.param);
    n.idx = 1;
  }
  SetStatus(n, NodeStatus::kRunning);
  const NodeStatus s = Tick(child);
  if (s != NodeStatus::kRunning) {
    n.idx = 0;
    if (IsCompleted(s)) HaltChild(child);
  }
  return s;
}

// RunOnce: ticks its child until it finishes once; afterwards SKIPPED (then_skip, the default) or
// the child's result, for the rest of the instance's life.
NodeStatus Executor::TickRunOnce(RtNode& n, int32_t i) {
  if (n.t0 != 0) {
    return ct_.nodes[i].param != 0 ? NodeStatus::kSkipped : static_cast<NodeStatus>(n.t0 - 1);
  }
  const int32_t child = n.children[0];
  SetStatus(n, NodeStatus::kRunning);
  const NodeStatus s = Tick(child);
  if (IsCompleted(s)) {
    n.t0 = 1 + static_cast<int64_t>(s);
    HaltChild(child);
  }
  return s;
}

// LoopInt / LoopBool / LoopDouble / LoopString: while the queue has items (a literal "1;2;3"
// copied when the loop starts, or a blackboard entry holding a std::vector<double> or a
// ';'-separated string, consumed as it goes), pops one into `value` and ticks the child; RUNNING
// after each item, FAILURE when the child fails, `if_empty` (SUCCESS) once the queue is empty.
// idx: 1 while the child runs; aux: the next literal item.
NodeStatus Executor::TickQueueLoop(RtNode& n, int32_t i) {
  const CompiledNode& d = ct_.nodes[i];
  if (n.status == NodeStatus::kIdle) n.idx = n.aux = 0;
  bool popped = false;
  if (n.idx == 0) {
    Slot* out = d.slots[1] >= 0 ? &slots_[d.slots[1]] : nullptr;
    if (d.slots[0] < 0) {
      if (static_cast<size_t>(n.aux) < d.values.size()) {
        if (out != nullptr) out->value = d.values[n.aux];
        ++n.aux;
        popped = true;
      }
    } else {
      Slot& q = slots_[d.slots[0]];
      if (q.set) {
        PortValue item;
        if (auto* v = std::get_if<std::vector<double>>(&q.value); v != nullptr && !v->empty()) {
          auto conv = ScriptToPort(ScriptValue::Number(v->front()), d.value_type);
          v->erase(v->begin());
          if (!conv.ok()) {
            RecordError(InvalidArgumentError(Describe(i) + ": queue item: " + conv.status().message()));
            return NodeStatus::kFailure;
          }
          item = std::move(conv).value();
          popped = true;
        } else if (auto* str = std::get_if<std::string>(&q.value); str != nullptr && !str->empty()) {
          const size_t semi = str->find(';');
          const std::string head = str->substr(0, semi);
          str->erase(0, semi == std::string::npos ? str->size() : semi + 1);
          auto conv = ParsePortValue(d.value_type, head);
          if (!conv.ok()) {
            RecordError(InvalidArgumentError(Describe(i) + ": queue item \"" + head + "\": " +
                                             conv.status().message()));
            return NodeStatus::kFailure;
          }
          item = std::move(conv).value();
          popped = true;
        }
        if (popped) {
          ++q.seq;
          if (out != nullptr) out->value = std::move(item);
        }
      }
    }
    if (popped && out != nullptr) {
      out->set = true;
      ++out->seq;
    }
  }
  if (!popped && n.idx == 0) return static_cast<NodeStatus>(d.param);
  SetStatus(n, NodeStatus::kRunning);
  const int32_t child = n.children[0];
  const NodeStatus s = Tick(child);
  n.idx = s == NodeStatus::kRunning ? 1 : 0;
  if (IsCompleted(s)) HaltChild(child);
  if (s == NodeStatus::kFailure) return s;
  return NodeStatus::kRunning;
}

}  // namespace btrl::bt::internal
