#include "core/bt/node_status.h"

namespace btrl::bt {

const char* NodeStatusName(NodeStatus status) {
  switch (status) {
    case NodeStatus::kIdle: return "IDLE";
    case NodeStatus::kRunning: return "RUNNING";
    case NodeStatus::kSuccess: return "SUCCESS";
    case NodeStatus::kFailure: return "FAILURE";
    case NodeStatus::kSkipped: return "SKIPPED";
  }
  return "UNKNOWN";
}

std::ostream& operator<<(std::ostream& os, NodeStatus status) { return os << NodeStatusName(status); }

}  // namespace btrl::bt
