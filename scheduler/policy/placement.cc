#include "scheduler/policy/placement.h"

#include <algorithm>

namespace btrl::scheduler {

std::vector<std::pair<int64_t, std::string>> PlaceRuns(const std::vector<int64_t>& pending,
                                                        std::vector<LearnerSlots> learners) {
  std::vector<std::pair<int64_t, std::string>> out;
  for (int64_t run : pending) {
    LearnerSlots* best = nullptr;
    for (LearnerSlots& l : learners) {
      const int free = l.slots - l.hosted;
      if (free <= 0) continue;
      if (best == nullptr || free > best->slots - best->hosted || (free == best->slots - best->hosted && l.id < best->id)) {
        best = &l;
      }
    }
    if (best == nullptr) break;
    ++best->hosted;
    out.push_back({run, best->id});
  }
  return out;
}

}  // namespace btrl::scheduler
