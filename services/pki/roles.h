// The roles of a btrl sweep and the DDS topics each may publish and subscribe: the access-control
// table that `btrl pki issue --role` writes into a participant's permissions document. It mirrors
// who creates which writer and reader in scheduler/app, services/learner, workers/app and the CLI
// (topic names from services/common/topics.h); anything not listed is denied.
//
// Thread safety: immutable tables; free functions.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"

namespace btrl::pki {

enum class Role {
  kScheduler,  // btrl scheduler, and the operator's `btrl sweep` client on its host
  kLearner,    // btrl learner
  kWorker,     // btrl worker: transitions, action requests, summaries, heartbeats; never weights or control
  kReader,     // dashboards and monitors: summaries and status only, publishes nothing
};

// "scheduler" | "learner" | "worker" | "reader"; anything else is an InvalidArgument naming the
// accepted values.
StatusOr<Role> RoleFromName(const std::string& name);
const char* RoleName(Role role);

struct TopicGrants {
  std::vector<std::string> publish;    // exact topic names, sorted
  std::vector<std::string> subscribe;  // exact topic names, sorted
};

TopicGrants GrantsFor(Role role);

// True if `topic` is in `grants.publish` (resp. subscribe).
bool MayPublish(const TopicGrants& grants, const std::string& topic);
bool MaySubscribe(const TopicGrants& grants, const std::string& topic);

}  // namespace btrl::pki
