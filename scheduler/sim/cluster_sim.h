// ClusterSim: a discrete-event simulation of a sweep on a cluster, driving the real placement
// policy (scheduler/policy/placement_policy.h) with what a cluster would tell the scheduler:
// learner hosts with slots and worker hosts with workers joining, failing (exponential time between
// failures, exponential repair) and returning, one mass failure of a fraction of the hosts at once,
// runs loading on their learner, episodes taking their (deterministic, per run and episode)
// durations, checkpoints arriving from learners. It measures slot utilisation, the wall-clock cost
// of the policy's decisions, memory, the time to re-place work after the mass failure and the
// makespan against the ideal, and checks the sweep's outcome as a results database would see it:
// every run finishes exactly once, every training episode is committed exactly once, in order.
//
// Simulated time is in seconds. Every random draw derives from SimOptions::seed (btrl::Rng), so a
// simulation is reproducible; only the wall-clock figures vary between runs.
//
// Thread safety: RunSimulation is reentrant (no globals).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace btrl::scheduler::sim {

struct SimOptions {
  uint64_t seed = 1;
  // Cluster.
  int learner_hosts = 50;
  int slots_per_host = 4;        // one learner process per host with this many slots
  int worker_hosts = 100;
  int workers_per_host = 10;
  // Sweep: runs cycle through `contexts` (the number of training contexts, as Table 1's n).
  int runs = 10000;
  int episodes = 2000;           // training episodes per run
  int eval_every = 20;           // a curve point (one eval per training context) every this many
  std::vector<int> contexts = {1, 5, 10, 20, 30};
  int validation = 20;           // validation contexts evaluated after the last episode
  int checkpoint_every = 100;    // the learner checkpoints after every this many training episodes
  // Durations (s). Episodes are lognormal around the medians, times a per-run factor (lognormal).
  double train_s = 0.25;         // a training episode: Bullet + central inference + gradient steps
  double eval_s = 0.12;          // an evaluation episode (frozen policy, no gradient steps)
  double episode_sigma = 0.35;
  double run_sigma = 0.3;
  double net_s = 0.001;          // one message between processes
  double load_s = 0.5;           // a learner loading a fresh run
  double resume_s = 2.0;         // a learner loading a run from its checkpoint (state + replay)
  double checkpoint_s = 0.3;     // a checkpoint's upload to the scheduler
  double learner_timeout_s = 3.0;  // a silent learner is declared gone after this
  double worker_timeout_s = 2.0;
  // Failures. mtbf_h <= 0: no random failures.
  double mtbf_h = 24.0;          // mean up time of a host (hours)
  double repair_s = 600.0;       // mean down time of a host
  double mass_at = 0.3;          // mass failure once this fraction of runs finished; < 0: none
  double mass_fraction = 0.10;   // of the learner hosts and of the worker hosts
  double mass_repair_s = 1800.0; // fixed down time of the mass-failed hosts
  double sample_s = 0;           // utilisation sample period; 0: about 25 samples over the ideal
  double time_limit_factor = 20; // give up after this many ideal makespans (a stuck sweep)
  // Time policy calls with this thread's CPU clock instead of the wall clock: immune to the
  // preemption of a loaded machine, but each reading is a system call (~0.2 us) on Linux.
  bool cpu_clock = false;
};

// Checks the options; the error names the field.
Status ValidateSimOptions(const SimOptions& o);

struct UtilSample {
  double t = 0;
  int live_slots = 0;
  double occupied = 0;    // over the period: slot-time holding a run / live slot-time
  double productive = 0;  // slot-time whose run has an episode running / live slot-time
  size_t pending = 0, placed = 0, finished = 0;
  size_t live_workers = 0, busy_workers = 0;
};

struct SimReport {
  std::vector<UtilSample> samples;
  // Utilisation of the slots that were up: overall, and in steady state (after the first fill,
  // while runs were still waiting for a slot, i.e. while an idle slot is pure waste).
  double occupied_overall = 0, productive_overall = 0;
  double occupied_steady = 0, productive_steady = 0;
  double steady_s = 0;
  // Makespan against the ideal: max(sum of the runs' sequential work / slots, the longest run,
  // all episode work / workers), no latencies, no failures; and against the slots actually up.
  double makespan_s = 0, ideal_s = 0, ideal_up_s = 0, longest_run_s = 0, mean_live_slots = 0;
  // The policy's cost in wall-clock time.
  uint64_t events = 0, policy_calls = 0, decisions = 0, placements = 0, assignments = 0;
  double policy_wall_s = 0, max_call_us = 0, sim_wall_s = 0;
  double call_p50_us = 0, call_p99_us = 0, call_p999_us = 0;  // of a uniform sample of calls
  // Memory.
  long rss_kb = 0, peak_rss_kb = 0;
  size_t policy_bytes_peak = 0;
  size_t event_queue_peak = 0;
  // Failures.
  int host_failures = 0, host_returns = 0;
  double mass_t = -1;
  int mass_learner_hosts = 0, mass_worker_hosts = 0;
  size_t mass_runs = 0, mass_leases = 0;      // displaced runs; episodes lost on worker hosts
  double mass_leases_replaced_s = -1;         // failure -> every lost episode handed out again
  double mass_runs_replaced_s = -1;           // failure -> every displaced run loaded again
  double mass_first_run_replaced_s = -1;
  // Outcome as the database sees it.
  int64_t runs_finished = 0, runs_finished_twice = 0, episodes_committed = 0, episodes_expected = 0;
  int64_t train_results_accepted = 0, eval_results_accepted = 0, results_refused = 0;
  std::vector<std::string> violations;  // broken guarantees (empty on success), the first 20
  uint64_t violation_count = 0;
};

StatusOr<SimReport> RunSimulation(const SimOptions& o);

}  // namespace btrl::scheduler::sim
