#include "core/bt/internal/builtin_nodes.h"

#include <algorithm>

namespace btrl::bt::internal {

NodeCategory CategoryOf(NodeKind kind) {
  switch (kind) {
    case NodeKind::kCondition: return NodeCategory::kCondition;
    case NodeKind::kSyncAction:
    case NodeKind::kStatefulAction:
    case NodeKind::kAlwaysSuccess:
    case NodeKind::kAlwaysFailure:
    case NodeKind::kScript:
    case NodeKind::kSetBlackboard:
    case NodeKind::kUnsetBlackboard:
    case NodeKind::kSleep: return NodeCategory::kAction;
    case NodeKind::kScriptCondition:
    case NodeKind::kWasEntryUpdated: return NodeCategory::kCondition;
    case NodeKind::kAsyncSequence:
    case NodeKind::kAsyncFallback:
    case NodeKind::kParallelAll:
    case NodeKind::kIfThenElse:
    case NodeKind::kWhileDoElse:
    case NodeKind::kTryCatch:
    case NodeKind::kSwitch:
    case NodeKind::kSequence:
    case NodeKind::kSequenceWithMemory:
    case NodeKind::kReactiveSequence:
    case NodeKind::kFallback:
    case NodeKind::kReactiveFallback:
    case NodeKind::kParallel:
    case NodeKind::kUserControl: return NodeCategory::kControl;
    default: return NodeCategory::kDecorator;
  }
}

const char* CategoryName(NodeCategory category) {
  switch (category) {
    case NodeCategory::kCondition: return "Condition";
    case NodeCategory::kAction: return "Action";
    case NodeCategory::kControl: return "Control";
    case NodeCategory::kDecorator: return "Decorator";
  }
  return "?";
}

std::string CategoryWithArticle(NodeCategory category) {
  return std::string(category == NodeCategory::kAction ? "an " : "a ") + CategoryName(category);
}

const std::vector<BuiltinNode>& Builtins() {
  static const std::vector<BuiltinNode> kBuiltins = {
      {"AlwaysSuccess", NodeKind::kAlwaysSuccess, {}},
      {"AlwaysFailure", NodeKind::kAlwaysFailure, {}},
      {"Sequence", NodeKind::kSequence, {}},
      {"SequenceWithMemory", NodeKind::kSequenceWithMemory, {}},
      {"ReactiveSequence", NodeKind::kReactiveSequence, {}},
      {"Fallback", NodeKind::kFallback, {}},
      {"ReactiveFallback", NodeKind::kReactiveFallback, {}},
      {"Parallel",
       NodeKind::kParallel,
       {InputPort<int>("success_count", -1,
                       "successes needed to succeed; negative: children + value + 1"),
        InputPort<int>("failure_count", 1,
                       "failures needed to fail; negative: children + value + 1")}},
      {"Inverter", NodeKind::kInverter, {}},
      {"ForceSuccess", NodeKind::kForceSuccess, {}},
      {"ForceFailure", NodeKind::kForceFailure, {}},
      {"RetryUntilSuccessful",
       NodeKind::kRetryUntilSuccessful,
       {InputPort<int>("num_attempts", "attempts before failing; -1: retry forever")}},
      {"Repeat",
       NodeKind::kRepeat,
       {InputPort<int>("num_cycles", "successes before succeeding; -1: repeat forever")}},
      {"KeepRunningUntilFailure", NodeKind::kKeepRunningUntilFailure, {}},
      {"Timeout",
       NodeKind::kTimeout,
       {InputPort<int>("msec", "halt the child and fail after this time [ms]; 0: never")}},
      {"Delay",
       NodeKind::kDelay,
       {InputPort<int>("delay_msec", "wait this long before ticking the child [ms]")}},
      {"Script", NodeKind::kScript, {}, {"code"}},
      {"ScriptCondition", NodeKind::kScriptCondition, {}, {"code"}},
      {"SetBlackboard", NodeKind::kSetBlackboard, {}, {"value", "output_key"}},
      {"UnsetBlackboard", NodeKind::kUnsetBlackboard, {}, {"key"}},
      {"Sleep", NodeKind::kSleep, {InputPort<int>("msec", "how long to sleep [ms]")}},
      {"WasEntryUpdated", NodeKind::kWasEntryUpdated, {}, {"entry"}},
      {"AsyncSequence", NodeKind::kAsyncSequence, {}},
      {"AsyncFallback", NodeKind::kAsyncFallback, {}},
      {"ParallelAll",
       NodeKind::kParallelAll,
       {InputPort<int>("max_failures", 1,
                       "failures that make it fail; negative: children + value + 1")}},
      {"IfThenElse", NodeKind::kIfThenElse, {}, {}, 2, 3},
      {"WhileDoElse", NodeKind::kWhileDoElse, {}, {}, 2, 3},
      {"TryCatch", NodeKind::kTryCatch, {}, {"catch_on_halt"}, 2, -1},
      {"Switch2", NodeKind::kSwitch, {}, {"variable", "case_1", "case_2"}, 3, 3},
      {"Switch3", NodeKind::kSwitch, {}, {"variable", "case_1", "case_2", "case_3"}, 4, 4},
      {"Switch4", NodeKind::kSwitch, {}, {"variable", "case_1", "case_2", "case_3", "case_4"}, 5, 5},
      {"Switch5", NodeKind::kSwitch, {},
       {"variable", "case_1", "case_2", "case_3", "case_4", "case_5"}, 6, 6},
      {"Switch6", NodeKind::kSwitch, {},
       {"variable", "case_1", "case_2", "case_3", "case_4", "case_5", "case_6"}, 7, 7},
      {"RunOnce", NodeKind::kRunOnce, {}, {"then_skip"}},
      {"Precondition", NodeKind::kPrecondition, {}, {"if", "else"}},
      {"LoopInt", NodeKind::kLoop, {}, {"queue", "if_empty", "value"}},
      {"LoopBool", NodeKind::kLoop, {}, {"queue", "if_empty", "value"}},
      {"LoopDouble", NodeKind::kLoop, {}, {"queue", "if_empty", "value"}},
      {"LoopString", NodeKind::kLoop, {}, {"queue", "if_empty", "value"}},
      {"SkipUnlessUpdated", NodeKind::kSkipUnlessUpdated, {}, {"entry"}},
      {"WaitValueUpdate", NodeKind::kWaitValueUpdate, {}, {"entry"}},
  };
  return kBuiltins;
}

const BuiltinNode* FindBuiltin(std::string_view id) {
  for (const BuiltinNode& b : Builtins()) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

bool IsReservedId(std::string_view id) {
  static constexpr std::string_view kKeywords[] = {
      "root", "BehaviorTree", "SubTree", "Action", "Condition", "Control", "Decorator",
      "TreeNodesModel"};
  return FindBuiltin(id) != nullptr ||
         std::find(std::begin(kKeywords), std::end(kKeywords), id) != std::end(kKeywords);
}

const PortList& NoPorts() {
  static const PortList kNone;
  return kNone;
}

int ParallelThreshold(int t, int num_children) {
  return t < 0 ? std::max(num_children + t + 1, 0) : t;
}

Status CheckBuiltinArgs(NodeKind kind, int arg0, int arg1, int num_children) {
  switch (kind) {
    case NodeKind::kParallel: {
      if (ParallelThreshold(arg0, num_children) > num_children) {
        return InvalidArgumentError("success_count " + std::to_string(arg0) + " exceeds the " +
                                    std::to_string(num_children) + " children: it can never succeed");
      }
      if (ParallelThreshold(arg1, num_children) > num_children) {
        return InvalidArgumentError("failure_count " + std::to_string(arg1) + " exceeds the " +
                                    std::to_string(num_children) + " children: it can never fail");
      }
      return Status::Ok();
    }
    case NodeKind::kRetryUntilSuccessful:
      if (arg0 < -1) return InvalidArgumentError("num_attempts must be -1 or >= 0");
      return Status::Ok();
    case NodeKind::kRepeat:
      if (arg0 < -1) return InvalidArgumentError("num_cycles must be -1 or >= 0");
      return Status::Ok();
    case NodeKind::kTimeout:
      if (arg0 < 0) return InvalidArgumentError("msec must be >= 0");
      return Status::Ok();
    case NodeKind::kDelay:
      if (arg0 < 0) return InvalidArgumentError("delay_msec must be >= 0");
      return Status::Ok();
    case NodeKind::kSleep:
      if (arg0 < 0) return InvalidArgumentError("msec must be >= 0");
      return Status::Ok();
    case NodeKind::kParallelAll:
      if (ParallelThreshold(arg0, num_children) > num_children) {
        return InvalidArgumentError("max_failures " + std::to_string(arg0) + " exceeds the " +
                                    std::to_string(num_children) + " children: it can never fail");
      }
      return Status::Ok();
    default:
      return Status::Ok();
  }
}

}  // namespace btrl::bt::internal
