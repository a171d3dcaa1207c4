#include "services/pki/roles.h"

#include <algorithm>

#include "services/common/topics.h"

namespace btrl::pki {
namespace {

namespace topics = btrl::dds::topics;

TopicGrants Sorted(TopicGrants g) {
  std::sort(g.publish.begin(), g.publish.end());
  std::sort(g.subscribe.begin(), g.subscribe.end());
  return g;
}

}  // namespace

StatusOr<Role> RoleFromName(const std::string& name) {
  if (name == "scheduler") return Role::kScheduler;
  if (name == "learner") return Role::kLearner;
  if (name == "worker") return Role::kWorker;
  if (name == "reader") return Role::kReader;
  return InvalidArgumentError("unknown role '" + name + "' (expected scheduler, learner, worker or reader)");
}

const char* RoleName(Role role) {
  switch (role) {
    case Role::kScheduler: return "scheduler";
    case Role::kLearner: return "learner";
    case Role::kWorker: return "worker";
    case Role::kReader: return "reader";
  }
  return "?";
}

TopicGrants GrantsFor(Role role) {
  switch (role) {
    case Role::kScheduler:
      // scheduler/app/scheduler_service.cc, plus the sweep client (services/cli/sweep_command.cc)
      // so that the operator can launch sweeps with the scheduler's identity.
      return Sorted({{topics::kAssign, topics::kPlacement, topics::kCheckpointDown, topics::kSweepReply,
                      topics::kSweepStatus, topics::kSweepRequest},
                     {topics::kWorkerStatus, topics::kLearnerStatus, topics::kEpisodeSummary,
                      topics::kCheckpointUp, topics::kSweepRequest, topics::kSweepReply, topics::kSweepStatus}});
    case Role::kLearner:
      // services/learner/learner_service.cc; transitions for workers acting on a weight snapshot;
      // the sweep status tells a learner whether the scheduler hears it.
      return Sorted({{topics::kActReply, topics::kLearnerStatus, topics::kCheckpointUp, topics::kWeights},
                     {topics::kActRequest, topics::kPlacement, topics::kCheckpointDown, topics::kTransitions,
                      topics::kSweepStatus}});
    case Role::kWorker:
      // workers/app/worker_service.cc. Not weights (no worker reads them at max_policy_lag 0) and
      // no control topic: a stolen worker identity can neither steal policies nor steer a sweep.
      // The sweep status (summaries a reader may see too) tells a worker whether the scheduler
      // hears it.
      return Sorted({{topics::kActRequest, topics::kEpisodeSummary, topics::kWorkerStatus, topics::kTransitions},
                     {topics::kAssign, topics::kActReply, topics::kSweepStatus}});
    case Role::kReader:
      return Sorted({{},
                     {topics::kEpisodeSummary, topics::kWorkerStatus, topics::kLearnerStatus,
                      topics::kSweepStatus}});
  }
  return {};
}

bool MayPublish(const TopicGrants& grants, const std::string& topic) {
  return std::binary_search(grants.publish.begin(), grants.publish.end(), topic);
}

bool MaySubscribe(const TopicGrants& grants, const std::string& topic) {
  return std::binary_search(grants.subscribe.begin(), grants.subscribe.end(), topic);
}

}  // namespace btrl::pki
