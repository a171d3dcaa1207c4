// The topics whose samples are addressed to one reader, and the member that addresses them: an
// action request to its learner, an action reply and an episode assignment to their worker. Their
// readers subscribe with Participant::MakeReaderWhere on that member, so each sample reaches only
// its addressee (the writers filter) instead of every learner or worker on the domain.
#pragma once

namespace btrl::dds {

// Registers the members with RegisterFilterMember (dds.h), once per process; Participant::Create
// calls it.
void RegisterAddressedTopics();

}  // namespace btrl::dds
