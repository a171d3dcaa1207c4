// ServiceLoopCost: what the walks left in scheduler/app/scheduler_service.cc around its
// PlacementPolicy cost at a given cluster size. Placement and assignment are the policy's (timed
// by the simulation itself); what the service still does by walking its own maps is
//   CheckStalls    every run, 10 times a second (a placed run whose training has not moved);
//   CheckLiveness  every worker and learner, 10 times a second (heartbeat timeouts);
//   PublishStatus  every run of every sweep and every worker and learner, twice a second (the
//                  sweep status sample and the status file).
// This measures those walks over the same container and element types, with a real policy holding
// the runs (the service asks it for each run's progress), so the report can say at which size the
// service, rather than the policy, stops keeping up. It emulates the walks' shape; it does not run
// the service (which needs DDS and SQLite). Times are this thread's CPU time.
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
  double stalls_us = 0;    // one CheckStalls pass
  double liveness_us = 0;  // one CheckLiveness pass
  double status_us = 0;    // one PublishStatus walk (runs, workers, learners; no serialisation)
  // CPU share of one core at the service's rates (10/s, 10/s, 2/s).
  double cpu_share() const { return (stalls_us * 10 + liveness_us * 10 + status_us * 2) * 1e-6; }
};

ServiceLoopCost MeasureServiceLoops(const ServiceLoopSize& size);

}  // namespace btrl::scheduler::sim
