#include "scheduler/policy/placement.h"

#include <queue>

namespace btrl::scheduler {

std::vector<std::pair<int64_t, std::string>> PlaceRuns(const std::vector<int64_t>& pending,
                                                        std::vector<LearnerSlots> learners) {
  // A heap of (free slots, learner): the top has the most free slots, then the smallest id. The
  // earlier form scanned every learner for every run, O(P x L) per placement round.
  auto worse = [&](size_t a, size_t b) {
    const int fa = learners[a].slots - learners[a].hosted, fb = learners[b].slots - learners[b].hosted;
    return fa != fb ? fa < fb : learners[a].id > learners[b].id;
  };
  std::priority_queue<size_t, std::vector<size_t>, decltype(worse)> heap(worse);
  for (size_t i = 0; i < learners.size(); ++i) {
    if (learners[i].slots - learners[i].hosted > 0) heap.push(i);
  }
  std::vector<std::pair<int64_t, std::string>> out;
  for (int64_t run : pending) {
    if (heap.empty()) break;
    const size_t best = heap.top();
    heap.pop();
    ++learners[best].hosted;
    out.push_back({run, learners[best].id});
    if (learners[best].slots - learners[best].hosted > 0) heap.push(best);
  }
  return out;
}

}  // namespace btrl::scheduler
