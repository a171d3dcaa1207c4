#include "services/common/addressed_topics.h"

#include <mutex>
#include <string_view>

#include "idl/dds/btrlPubSubTypes.h"
#include "services/common/dds.h"

namespace btrl::dds {
namespace {

// A member of the deserialised sample, without a copy (the filter runs for every sample and reader).
template <size_t N>
std::string_view View(const eprosima::fastrtps::fixed_string<N>& s) {
  return std::string_view(s.c_str(), s.size());
}

}  // namespace

void RegisterAddressedTopics() {
  static std::once_flag once;
  std::call_once(once, [] {
    RegisterFilterMember<msg::ActRequestPubSubType>(
        "learner_id", [](const msg::ActRequest& m) { return View(m.learner_id()); });
    RegisterFilterMember<msg::ActReplyPubSubType>(
        "worker_id", [](const msg::ActReply& m) { return View(m.worker_id()); });
    RegisterFilterMember<msg::EpisodeAssignmentPubSubType>(
        "worker_id", [](const msg::EpisodeAssignment& m) { return View(m.worker_id()); });
  });
}

}  // namespace btrl::dds
