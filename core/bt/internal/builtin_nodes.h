// The built-in node types every Factory knows: their IDs, kinds and ports (as BT.CPP v4 declares
// them), the XML keywords no registered node may take, and the argument checks shared by the parser
// (literal values) and the executor (blackboard values). Internal to btrl_bt.
//
// Thread safety: immutable tables.
#pragma once

#include <string_view>
#include <vector>

#include "core/bt/internal/compiled_tree.h"
#include "core/bt/port.h"
#include "core/common/status.h"

namespace btrl::bt::internal {

struct BuiltinNode {
  std::string_view id;
  NodeKind kind;
  PortList ports;  // bound by the PortBinder (literals or blackboard entries of these types)
  // Attributes the TreeCompiler reads itself (scripts, entry names, queues, literal statuses).
  std::vector<std::string_view> raw = {};
  int min_children = -1;  // -1: the category's rule (leaves 0, decorators 1, controls >= 1)
  int max_children = -1;
};

const std::vector<BuiltinNode>& Builtins();
// nullptr when `id` is not built in.
const BuiltinNode* FindBuiltin(std::string_view id);
// Built-in IDs and XML keywords (root, BehaviorTree, SubTree, Action, Condition, Control,
// Decorator, TreeNodesModel).
bool IsReservedId(std::string_view id);
const PortList& NoPorts();

// BT.CPP's reading of a Parallel threshold: a negative t means children + t + 1 (so -1 is "all").
int ParallelThreshold(int t, int num_children);

// Validates the integer arguments of the nodes that have them (Parallel: success_count and
// failure_count; RetryUntilSuccessful: num_attempts >= -1; Repeat: num_cycles >= -1; Timeout:
// msec >= 0; Delay: delay_msec >= 0). The message names the port and the reason, without context.
Status CheckBuiltinArgs(NodeKind kind, int arg0, int arg1, int num_children);

}  // namespace btrl::bt::internal
