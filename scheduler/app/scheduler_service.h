// SchedulerService (`btrl scheduler`): the sweep service's coordinator and the single writer of the
// results database. It turns launched sweep configs into runs (task x method x n contexts x K x
// seed), places runs on learner slots, hands each run's episodes to workers on leases (evaluation
// episodes first, then each run's next training episode, then the one after it — see
// `train_window`), tracks worker and learner heartbeats,
// re-assigns lost leases, re-places the runs of a learner that went away from their last committed
// checkpoint, and commits episodes, curves, checkpoints and final evaluations.
//
// Crash safety: results reach the database only with the checkpoint that covers them
// (scheduler/policy/run_progress.h), so after a crash of any process the sweep continues from
// committed checkpoints and, runs being deterministic, ends with the results an uninterrupted
// sweep gives. A restarted scheduler takes a new incarnation id; learners drop what the old one
// placed and workers ignore its leases.
//
// Thread safety: Run() blocks on the calling thread until the stop flag; DDS callbacks only queue.
#pragma once

#include <atomic>
#include <memory>
#include <string>

#include "core/common/status.h"
#include "services/common/dds.h"

namespace btrl::scheduler {

struct SchedulerOptions {
  std::string db;                 // the results database (created if missing)
  dds::DdsOptions dds;
  std::string status_file;        // empty: "<db>.status.json" (read by `btrl sweep status`)
  double worker_timeout_s = 2.0;  // a worker silent this long is gone
  double learner_timeout_s = 3.0;
  int max_item_failures = 5;      // an episode failing this often fails its run
  int runs_per_slot = 1;          // runs placed per learner slot: with 2, while one run's worker simulates,
                                  // its slot trains another (lag 0 keeps each run sequential)
  int train_window = 1;           // training episodes of a run out at once: with 2, episode e + 1's worker
                                  // resets and reaches its first decision while e runs; the learner serves
                                  // e + 1 only after e has ended, so results do not change. 1 measured
                                  // faster as a sweep (docs/service-measurements.md): the worker held
                                  // ahead is a process the two cores also have to run
};

class SchedulerService {
 public:
  static StatusOr<std::unique_ptr<SchedulerService>> Create(const SchedulerOptions& options);
  ~SchedulerService();
  Status Run(const std::atomic<bool>* stop);

 private:
  class Impl;
  explicit SchedulerService(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace btrl::scheduler
