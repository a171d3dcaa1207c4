// ActionObserver: hears every Action Node (parameterized or not, including AlwaysSuccess and
// AlwaysFailure) start and end, e.g. to attribute rewards to the parameterized action that ran.
//
// Order for one action: [ParameterSource::SelectParameters] -> OnActionStart -> OnStart()/Run() ...
// -> OnActionEnd, where the end comes with the kSuccess/kFailure result, or with kIdle and
// halted == true when a parent halted the action while it was running. A sync action starts and
// ends within the same tick.
//
// Thread safety: called from the thread that ticks the instance. Must not throw.
#pragma once

#include <span>
#include <string>

#include "core/bt/node_status.h"
#include "core/bt/parameter_space.h"

namespace btrl::bt {

// Identifies the action; the references point into the immutable Tree and outlive the call.
struct ActionInfo {
  int an_index;                        // 1..n for a parameterized action, 0 otherwise
  const std::string& node_id;          // "MoveRelative"
  const std::string& node_name;        // XML name, else the ID
  const std::string& path;             // unique path in the expanded tree
  int line;                            // XML line
  const ParameterizedAction* action;   // nullptr when an_index == 0
};

class ActionObserver {
 public:
  virtual ~ActionObserver();

  // theta: the clipped values the action runs with (empty for a non-parameterized action).
  virtual void OnActionStart(const ActionInfo& a, std::span<const double> theta) {}
  // result: kSuccess or kFailure; kIdle when halted.
  virtual void OnActionEnd(const ActionInfo& a, NodeStatus result, bool halted) {}
};

}  // namespace btrl::bt
