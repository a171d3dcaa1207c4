// ServiceLoopCost: what the scans in today's scheduler/app/scheduler_service.cc cost at a given
// cluster size. The service keeps its runs in one std::map and, instead of the incremental
// structures of PlacementPolicy, walks all of them: on every learner status message (each learner
// sends 4 per second), in Place() (10 per second; for every learner it counts that learner's runs
// over all runs), and on every pass of its loop in CommitReady() and Assign(). This measures those
// walks over the same containers and element types (RunProgress included), so the report can say at
// which size the service, rather than the policy, stops keeping up. It emulates the loops' shape;
// it does not run the service (which needs DDS and SQLite). Times are this thread's CPU time.
//
// Thread safety: reentrant.
#pragma once

#include <cstdint>

namespace btrl::scheduler::sim {

struct ServiceLoopSize {
  int learners = 50;     // learner processes (one per learner host)
  int slots = 4;         // per learner
  int workers = 1000;
  int runs = 10000;      // runs in the scheduler's map (pending, placed and done)
};

struct ServiceLoopCost {
  double learner_status_us = 0;  // one LearnerStatus message: a walk over every run
  double place_us = 0;           // one Place(): pending scan + hosted count per learner
  double commit_ready_us = 0;    // one CommitReady() with nothing to commit
  double assign_idle_us = 0;     // one Assign() when no run has work ready (the common pass)
  // CPU share of one core at the service's rates: LearnerStatus 4/s per learner, Place 10/s, and
  // CommitReady + Assign once per loop pass at `passes_per_s`.
  double cpu_share(double passes_per_s) const;
  int learners = 0;
};

ServiceLoopCost MeasureServiceLoops(const ServiceLoopSize& size);

}  // namespace btrl::scheduler::sim
