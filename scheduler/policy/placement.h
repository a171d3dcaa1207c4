// Placement: which learner hosts which pending run. Pure. Fills free slots, most free first, so
// every slot is busy while there are runs and load spreads evenly across learner hosts; a learner
// host that comes back (or a new one) simply offers free slots again.
//
// PlaceRuns is the one-shot form (the caller rebuilds the slot list every time); SlotPool
// (scheduler/policy/slot_pool.h) keeps the same rule incrementally for a cluster-sized sweep.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace btrl::scheduler {

struct LearnerSlots {
  std::string id;
  int slots = 0;
  int hosted = 0;    // runs placed on it now
  std::string host;  // the machine it runs on (informational here; SlotPool removes by host)
};

// Pairs (run, learner id) for as many of `pending` (in order) as there are free slots. Each run
// goes to the learner with the most free slots, ties to the smallest id. O((P + L) log L).
std::vector<std::pair<int64_t, std::string>> PlaceRuns(const std::vector<int64_t>& pending,
                                                        std::vector<LearnerSlots> learners);

}  // namespace btrl::scheduler
