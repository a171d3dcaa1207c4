// PlacementPolicy: the whole placement side of the sweep scheduler as pure code — runs waiting for
// a learner slot, runs placed on learners (SlotPool), their episodes out on workers (LeaseTable)
// and each run's bookkeeping between checkpoints (RunProgress). The caller (scheduler/app, or the
// simulator in scheduler/sim) feeds it what happened (hosts and processes joining and going away,
// a run loaded on its learner, results, checkpoints) and carries out what Decide() returns
// (placement and assignment messages), so the same decisions are taken with DDS or in simulation.
//
// Rules:
//  - Every free slot gets a pending run; runs that were placed before (moved off a lost learner,
//    or resumed from the database) go before runs that never started, each first come first served.
//  - A learner (or its whole host) going away sends its runs back to pending, rewound to their last
//    committed checkpoint; their leases end (the caller cancels them at live workers). A learner
//    host that comes back re-registers (AddLearner) and, all its slots being free, is filled first.
//  - A worker (or host) going away: its leases end and their items are handed out again.
//  - A run's episodes are handed out only once its learner confirmed the placement (RunLoaded),
//    evaluation work first, then next training episodes, then training episodes ahead of one still
//    out (a training window of 2), round robin over runs, to the worker idle longest among those
//    serving the run's pool (lease_table.h: the service's pools are task names, so a robot gets
//    only its task's episodes).
//  - A run whose training is over gives its slot back and stays on its learner until its
//    evaluations are done (they need inference only), so the slot takes the next run.
//  - With a training window of 2, a training episode that goes back (lost worker, failed episode)
//    while a later one is out ends the later lease too: its worker only waits at the learner for
//    the earlier one, and with every worker waiting nobody would re-run it. The caller cancels
//    the ended lease at its worker.
//  - A placement has an epoch; results and checkpoints of an older placement are refused.
//
// Cost per decision or event: O(log n) in learners, workers and runs, plus the work the event
// itself carries (the runs of a lost host, the items of a run); no call scans the cluster.
//
// Thread safety: none; the scheduler's loop owns it.
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "core/common/status.h"
#include "scheduler/policy/lease_table.h"
#include "scheduler/policy/ready_queue.h"
#include "scheduler/policy/run_progress.h"
#include "scheduler/policy/slot_pool.h"

namespace btrl::scheduler {

// Run `run` goes to `learner` as placement `epoch`, resuming after `resume_episode` committed
// training episodes (0: fresh). The caller sends it with the checkpoint and later calls RunLoaded.
struct PlaceDecision {
  int64_t run = 0;
  std::string learner;
  uint64_t epoch = 0;
  int64_t resume_episode = 0;
};

struct Decisions {
  std::vector<PlaceDecision> placements;
  std::vector<Lease> assignments;  // item of run (at epoch) to worker, as lease id
};

// What a process or host going away, or a lease failing, took with it.
struct Displaced {
  std::vector<int64_t> runs;    // placed runs sent back to pending, rewound to their checkpoint
  std::vector<Lease> leases;    // leases that ended; on a live worker the caller cancels them
};

// What a result or checkpoint led to.
struct Settlement {
  bool accepted = false;            // false: stale, duplicate or unknown (nothing changed)
  std::vector<Commit> commits;      // to write, in order, in one transaction each
  std::optional<std::vector<EvalResult>> finished;  // the run finished: its validation results
  std::string learner;              // finished: the learner that hosted it (the caller drops it there)
  std::vector<Lease> ended;         // other leases this ended (a refused training result with a
                                    // later one out); the caller cancels them at their workers
};

struct PolicyOptions {
  uint64_t lease_id_salt = 0;  // see LeaseTable
};

struct PolicyCounters {
  uint64_t placements = 0, assignments = 0, rejected = 0, displaced_runs = 0, lost_leases = 0, commits = 0,
           finished = 0;
};

class PlacementPolicy {
 public:
  explicit PlacementPolicy(const PolicyOptions& options = {}) : leases_(options.lease_id_salt) {}

  // A run to place: shape, where it resumes (committed episodes, the committed curve) and the pool
  // of workers that may run its episodes. AlreadyExists for a run id not finished nor removed;
  // InvalidArgument for a shape with episodes < 1 or committed outside [0, episodes]. A run taken
  // out with RemoveRun may be added again (a stopped sweep resumed).
  Status AddRun(int64_t run, const RunShape& shape, int64_t committed = 0, std::vector<CurveResult> curve = {},
                const std::string& pool = "");

  // Processes and hosts. AddLearner / AddWorker also serve a return: a process that went away
  // (removed by a Lose* call) registers again. Errors as SlotPool / LeaseTable.
  Status AddLearner(const std::string& id, const std::string& host, int slots);
  Status AddWorker(const std::string& id, const std::string& host, const std::vector<std::string>& pools = {""});
  Displaced LoseLearner(const std::string& id);
  Displaced LoseWorker(const std::string& id);
  Displaced LoseHost(const std::string& host);  // every learner and worker on it

  // The learner confirmed placement `epoch` of `run`; false if it is not the current placement.
  bool RunLoaded(int64_t run, uint64_t epoch);
  // Results of a lease. A result that does not match its lease ends the lease and is refused.
  Settlement CompleteTrain(uint64_t lease, const TrainResult& r);
  Settlement CompleteEval(uint64_t lease, const EvalResult& r);
  // The episode failed on its worker, or the caller cancels it: the lease ends and the item is
  // handed out again. leases[0] is that lease (none if it was not out); any after it are training
  // leases of the same run ahead of it that ended too (see the rules), for the caller to cancel.
  // Failure limits are the caller's.
  Displaced FailLease(uint64_t lease);
  // A checkpoint from the run's learner for placement `epoch`.
  Settlement OfferCheckpoint(int64_t run, uint64_t epoch, PendingCheckpoint c);
  // Takes a run out of the sweep (stopped or failed by the caller): its slot frees, its leases end.
  std::vector<Lease> RemoveRun(int64_t run);

  // Fills free slots, then idle workers; `now` (the caller's clock) stamps the leases granted.
  // Call after any change; cheap when nothing can move.
  Decisions Decide(double now = 0);

  // Introspection. A finished run is forgotten but for its id (Progress() is nullptr then).
  const RunProgress* Progress(int64_t run) const;
  bool IsPlaced(int64_t run) const;
  // The current placement of a placed run (0 otherwise), and whether its learner confirmed it.
  uint64_t EpochOf(int64_t run) const;
  bool IsLoaded(int64_t run) const;
  const std::string* LearnerOf(int64_t run) const { return slots_.LearnerOf(run); }
  size_t pending_runs() const { return pending_.size(); }
  size_t placed_runs() const { return slots_.hosted(); }
  size_t finished_runs() const { return finished_ids_.size(); }
  size_t unfinished_runs() const { return runs_.size(); }
  const SlotPool& slots() const { return slots_; }
  const LeaseTable& leases() const { return leases_; }
  const PolicyCounters& counters() const { return counters_; }
  // Bytes held by the policy and everything it owns (an estimate from element and node sizes).
  size_t ApproxBytes() const;

 private:
  enum class Phase { kPending, kPlaced, kDone };
  struct Run {
    RunProgress progress;
    uint32_t pool = 0;
    Phase phase = Phase::kPending;
    uint64_t epoch = 0;
    bool loaded = false;
    bool was_placed = false;
    std::tuple<int, uint64_t, int64_t> pending_key;
  };
  void Enqueue(int64_t id, Run& r);
  void Unplace(int64_t id, Run& r, Displaced* out);
  void Refresh(int64_t id, Run& r);
  // The item of lease `lost` (already ended) goes back; training leases ahead of it end too.
  void LoseItem(const Lease& lost, Run& r, std::vector<Lease>* ended);
  ReadyQueue& ReadyOf(const Run& r) { return ready_[r.pool]; }
  Settlement Settle(int64_t id, Run& r);
  Run* Current(uint64_t lease_id, Lease* lease);

  SlotPool slots_;
  LeaseTable leases_;
  std::vector<ReadyQueue> ready_;             // by pool
  uint32_t next_pool_ = 0;                    // Decide starts its assignments here, round robin
  std::unordered_map<int64_t, Run> runs_;     // runs not finished
  std::unordered_set<int64_t> finished_ids_;
  // (0: placed before / resuming, 1: fresh; arrival; run): begin() is placed next.
  std::set<std::tuple<int, uint64_t, int64_t>> pending_;
  uint64_t next_arrival_ = 1, next_epoch_ = 1;
  PolicyCounters counters_;
};

}  // namespace btrl::scheduler
