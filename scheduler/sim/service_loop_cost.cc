#include "scheduler/sim/service_loop_cost.h"

#include <algorithm>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "scheduler/policy/placement_policy.h"

namespace btrl::scheduler::sim {
namespace {

// The fields of scheduler_service.cc's RunState, WorkerState and LearnerView that its walks read.
struct RunStateLite {
  enum Phase { kActive, kStopped, kDone, kFailed } phase = kActive;
  int64_t episodes = 2000;
  int64_t train_seen = -1;
  double train_moved_at = 0, stall_logged_at = 0;
};
struct WorkerLite {
  double last_seen = 0, busy = 0;
  uint64_t episodes_done = 0;
  bool alive = true;
};
struct LearnerLite {
  double last_seen = 0;
  int slots = 4;
  std::map<int64_t, uint64_t> hosted;
};

// This thread's CPU time: a loaded machine's preemption does not count.
double CpuUs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

template <typename F>
double TimeUs(F&& f, int reps) {
  const double t0 = CpuUs();
  for (int i = 0; i < reps; ++i) f();
  return (CpuUs() - t0) / reps;
}

volatile int64_t sink = 0;  // keeps the walks from being optimised away

}  // namespace

ServiceLoopCost MeasureServiceLoops(const ServiceLoopSize& size) {
  // A policy in the state of a sweep in full swing: every slot holds a loaded run with its
  // training episode out, the other runs wait.
  PlacementPolicy policy;
  std::map<int64_t, RunStateLite> runs;
  std::map<std::string, WorkerLite> workers;
  std::map<std::string, LearnerLite> learners;
  const RunShape shape{2000, 20, 10, 20};
  for (int l = 0; l < size.learners; ++l) {
    const std::string id = "learner" + std::to_string(l);
    (void)policy.AddLearner(id, "host" + std::to_string(l), size.slots);
    learners[id].slots = size.slots;
  }
  for (int w = 0; w < size.workers; ++w) {
    const std::string id = "worker" + std::to_string(w);
    (void)policy.AddWorker(id, "whost" + std::to_string(w / 10));
    workers[id];
  }
  for (int64_t r = 0; r < size.runs; ++r) {
    (void)policy.AddRun(r, shape);
    runs[r];
  }
  const Decisions d = policy.Decide();
  for (const PlaceDecision& p : d.placements) {
    policy.RunLoaded(p.run, p.epoch);
    learners[p.learner].hosted[p.run] = p.epoch;
  }
  policy.Decide();
  const int reps = std::max(1, 2000000 / std::max(1, size.runs + size.workers));
  ServiceLoopCost c;
  // CheckStalls: every run; an active one's progress from the policy.
  c.stalls_us = TimeUs([&] {
    int64_t n = 0;
    for (auto& [id, r] : runs) {
      const RunProgress* p = r.phase == RunStateLite::kActive ? policy.Progress(id) : nullptr;
      const int64_t done = p != nullptr ? p->train_done() : -1;
      if (p == nullptr || !policy.IsLoaded(id) || done != r.train_seen || done == r.episodes) {
        r.train_seen = done;
        r.train_moved_at = 1;
        continue;
      }
      n += r.train_moved_at < 0;
    }
    sink = sink + n;
  }, reps);
  // CheckLiveness: every worker and learner against its timeout.
  c.liveness_us = TimeUs([&] {
    int64_t n = 0;
    for (auto& [id, w] : workers) n += w.alive && 1.0 - w.last_seen > 2.0;
    for (auto& [id, l] : learners) n += 1.0 - l.last_seen > 3.0;
    sink = sink + n;
  }, reps);
  // PublishStatus: the slot and worker lists, then per run its phase, placement and progress.
  c.status_us = TimeUs([&] {
    int64_t n = 0;
    for (const auto& [id, l] : learners) n += l.slots + static_cast<int64_t>(l.hosted.size());
    for (const auto& [id, w] : workers) n += w.alive + static_cast<int64_t>(w.episodes_done);
    for (const auto& [id, r] : runs) {
      n += r.phase == RunStateLite::kActive && policy.IsPlaced(id);
      const RunProgress* p = r.phase == RunStateLite::kActive ? policy.Progress(id) : nullptr;
      if (p != nullptr) n += p->train_done() + r.episodes;
    }
    sink = sink + n;
  }, reps);
  return c;
}

}  // namespace btrl::scheduler::sim
