// Placement: which learner hosts which pending run. Pure. Fills free slots, most free first, so
// every slot is busy while there are runs and load spreads evenly across learner hosts; a learner
// host that comes back (or a new one) simply offers free slots again.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace btrl::scheduler {

struct LearnerSlots {
  std::string id;
  int slots = 0;
  int hosted = 0;  // runs placed on it now
};

// Pairs (run, learner id) for as many of `pending` (in order) as there are free slots.
std::vector<std::pair<int64_t, std::string>> PlaceRuns(const std::vector<int64_t>& pending,
                                                        std::vector<LearnerSlots> learners);

}  // namespace btrl::scheduler
