// NodeStatus: what a Behavior Tree node reports when ticked (BehaviorTree.CPP v4's NodeStatus).
// kSkipped comes only from the scripted pre-conditions (_skipIf, _while), RunOnce and
// SkipUnlessUpdated: the node did not run, and its parent goes on as if it were not there.
//
// Thread safety: plain values.
#pragma once

#include <cstdint>
#include <ostream>

namespace btrl::bt {

enum class NodeStatus : uint8_t {
  kIdle,     // not started, or reset after it finished or was halted; never returned by a tick
  kRunning,  // started and not finished: tick it again
  kSuccess,
  kFailure,
  kSkipped,  // the node was not executed; a skipped node stays idle
};

// "IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED" (BT.CPP's spelling).
const char* NodeStatusName(NodeStatus status);

// True for kSuccess and kFailure.
inline bool IsCompleted(NodeStatus status) {
  return status == NodeStatus::kSuccess || status == NodeStatus::kFailure;
}

std::ostream& operator<<(std::ostream& os, NodeStatus status);

}  // namespace btrl::bt
