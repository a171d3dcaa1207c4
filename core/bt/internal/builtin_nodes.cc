#include "core/bt/internal/builtin_nodes.h"

#include <algorithm>

namespace btrl::bt::internal {

NodeCategory CategoryOf(NodeKind kind) {
  switch (kind) {
    case NodeKind::kCondition: return NodeCategory::kCondition;
    case NodeKind::kSyncAction:
    case NodeKind::kStatefulAction:
    case NodeKind::kAlwaysSuccess:
    case NodeKind::kAlwaysFailure: return NodeCategory::kAction;
    case NodeKind::kSequence:
    case NodeKind::kSequenceWithMemory:
    case NodeKind::kReactiveSequence:
    case NodeKind::kFallback:
    case NodeKind::kReactiveFallback:
    case NodeKind::kParallel: return NodeCategory::kControl;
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
    default:
      return Status::Ok();
  }
}

}  // namespace btrl::bt::internal
