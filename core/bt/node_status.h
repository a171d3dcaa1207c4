// NodeStatus: what a Behavior Tree node reports when ticked (BehaviorTree.CPP's NodeStatus without
// SKIPPED, which btrl does not produce).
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
};

// "IDLE", "RUNNING", "SUCCESS", "FAILURE" (BT.CPP's spelling).
const char* NodeStatusName(NodeStatus status);

// True for kSuccess and kFailure.
inline bool IsCompleted(NodeStatus status) {
  return status == NodeStatus::kSuccess || status == NodeStatus::kFailure;
}

std::ostream& operator<<(std::ostream& os, NodeStatus status);

}  // namespace btrl::bt
