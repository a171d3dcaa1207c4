// StatusObserver: hears every status transition of every node of one TreeInstance, as
// BehaviorTree.CPP's StatusChangeLogger does: a node going IDLE -> RUNNING, RUNNING -> SUCCESS, a
// finished node reset to IDLE by its parent, a halt. Loggers (TextLogger, BtlogLogger) implement it;
// attach one with TreeInstance::SetStatusObserver.
//
// Node identity: `uid` is the node's 1-based position in the pre-order of the expanded tree
// (SubTree wrappers included), the `_uid` BT.CPP gives the same tree; Tree::node(uid - 1) describes
// it. SKIPPED is never reported (a skipped node stays IDLE, as in BT.CPP). With no observer the
// tick path pays one predictable branch per status write.
//
// Thread safety: called from the thread that ticks the instance. Must not throw.
#pragma once

#include <cstdint>

#include "core/bt/node_status.h"

namespace btrl::bt {

struct StatusChange {
  int64_t micros;  // the instance clock (InstanceOptions::clock) at the transition
  int uid;         // 1..Tree::node_count()
  NodeStatus previous;
  NodeStatus status;
};

class StatusObserver {
 public:
  virtual ~StatusObserver();
  virtual void OnStatusChange(const StatusChange& change) = 0;
};

}  // namespace btrl::bt
