#include "services/common/addressed_topics.h"

#include <mutex>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/dds.h"

namespace btrl::dds {

void RegisterAddressedTopics() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterFilterMember<msg::ActRequestPubSubType>(
        "learner_id", [](const msg::ActRequest& m) { return m.learner_id().to_string(); });
    RegisterFilterMember<msg::ActReplyPubSubType>(
        "worker_id", [](const msg::ActReply& m) { return m.worker_id().to_string(); });
    RegisterFilterMember<msg::EpisodeAssignmentPubSubType>(
        "worker_id", [](const msg::EpisodeAssignment& m) { return m.worker_id().to_string(); });
  });
}

}  // namespace btrl::dds
