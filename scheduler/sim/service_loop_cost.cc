#include "scheduler/sim/service_loop_cost.h"

#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "scheduler/policy/run_progress.h"

namespace btrl::scheduler::sim {
namespace {

// The fields of scheduler_service.cc's RunState that its loops read.
struct RunStateLite {
  int64_t id = 0, sweep_id = 1;
  std::unique_ptr<RunProgress> progress;
  enum Phase { kPending, kPlaced, kDone } phase = kPending;
  std::string learner;
  uint64_t epoch = 0;
  bool ready = false;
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

double ServiceLoopCost::cpu_share(double passes_per_s) const {
  return (learner_status_us * 4.0 * learners + place_us * 10.0 + (commit_ready_us + assign_idle_us) * passes_per_s) * 1e-6;
}

ServiceLoopCost MeasureServiceLoops(const ServiceLoopSize& size) {
  std::map<int64_t, RunStateLite> runs;
  std::vector<std::string> learners;
  for (int l = 0; l < size.learners; ++l) learners.push_back("learner" + std::to_string(l));
  const RunShape shape{2000, 20, 10, 20};
  // Every slot holds a run with its training episode out (nothing else ready); the rest wait.
  int placed = 0;
  for (int64_t r = 0; r < size.runs; ++r) {
    RunStateLite& s = runs[r];
    s.id = r;
    s.progress = std::make_unique<RunProgress>(shape, 0, std::vector<CurveResult>{});
    if (placed < size.learners * size.slots) {
      s.phase = RunStateLite::kPlaced;
      s.learner = learners[placed % size.learners];
      s.ready = true;
      s.progress->Leased({WorkKind::kEvalCurve, 0, 0});
      for (int c = 0; c < shape.num_training; ++c) s.progress->Leased({WorkKind::kEvalCurve, 0, c});
      s.progress->Leased({WorkKind::kTrain, 0, 0});
      ++placed;
    }
  }
  const int reps_walk = std::max(1, 2000000 / std::max(1, size.runs));
  ServiceLoopCost c;
  c.learners = size.learners;
  // Handle(LearnerStatus): for every run, if placed on this learner and not ready, look it up.
  c.learner_status_us = TimeUs([&] {
    int64_t n = 0;
    for (auto& [id, r] : runs) n += r.phase == RunStateLite::kPlaced && r.learner == learners[0] && !r.ready;
    sink = sink + n;
  }, reps_walk);
  // Place(): the pending scan, then for every learner a count of its runs over all runs.
  c.place_us = TimeUs([&] {
    std::vector<int64_t> pending;
    for (auto& [id, r] : runs) {
      if (r.phase == RunStateLite::kPending && r.progress != nullptr) pending.push_back(id);
    }
    int64_t n = 0;
    for (const std::string& l : learners) {
      int hosted = 0;
      for (const auto& [rid, r] : runs) hosted += r.phase == RunStateLite::kPlaced && r.learner == l;
      n += hosted;
    }
    sink = sink + n + static_cast<int64_t>(pending.size());
  }, std::max(1, reps_walk / std::max(1, size.learners)));
  // CommitReady(): TakeCommit and Finished on every live run, then the sweep's all-done check.
  std::vector<int64_t> sweep_runs;
  for (const auto& [id, r] : runs) sweep_runs.push_back(id);
  c.commit_ready_us = TimeUs([&] {
    int64_t n = 0;
    for (auto& [id, r] : runs) {
      if (r.progress == nullptr) continue;
      while (auto cm = r.progress->TakeCommit()) ++n;
      n += r.progress->Finished();
    }
    bool all = true;
    for (int64_t id : sweep_runs) all = all && runs[id].phase == RunStateLite::kDone;
    sink = sink + n + all;
  }, reps_walk);
  // Assign() when nothing is ready: the ready scan, then the first idle worker tries every ready
  // run twice (evaluation pass, training pass) before giving up.
  c.assign_idle_us = TimeUs([&] {
    std::vector<RunStateLite*> ready;
    for (auto& [id, r] : runs) {
      if (r.phase == RunStateLite::kPlaced && r.ready) ready.push_back(&r);
    }
    int64_t n = 0;
    for (int pass = 0; pass < 2; ++pass) {
      for (RunStateLite* r : ready) n += static_cast<int64_t>(r->progress->Ready(1).size());
    }
    sink = sink + n;
  }, reps_walk);
  return c;
}

}  // namespace btrl::scheduler::sim
