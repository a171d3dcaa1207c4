// RunLearner: one run's SAC learning side (the Learner of bt-sac, bt-sac-episode and sac,
// services/train/learner.h) — its replay table (behind the SB3 rate limiter), its SAC
// learner and the policy it acts with — with no transport and no episode loop. The in-process
// Trainer and the learner service both drive it the same way: for each transition, Insert (which
// takes the gradient steps the rate limiter allows), and before each action, Explore/Greedy with
// the weights after every earlier transition's gradient steps. Driven in the same order, it
// produces the same floats wherever it runs.
//
// max_policy_lag k > 0 acts before it trains: Insert leaves the gradient steps of the last k
// transitions owed, the action is chosen, then Settle() takes the steps down to k - 1 owed
// transitions. The action at a decision is thus chosen with weights missing exactly the updates of
// the k transitions before it (fewer in the warm-up), a fixed schedule, so lag k is as
// deterministic as lag 0; the learner service answers the worker first and settles while the
// worker simulates, overlapping the two. Insert, Explore/Greedy, Settle: the order both drivers keep.
// Episode ends settle too, so with k = 1 nothing is owed between episodes; with k > 1 the last
// k - 1 transitions' steps stay owed (and are never taken at the run's end).
//
// Randomness: minibatch sampling and the actor's update noise come from the run's replay and
// update streams (state of this object, checkpointed); an episode's exploration noise comes from
// the caller's per-episode stream (RunPlan::ExploreStream).
//
// Thread safety: none; one thread drives a RunLearner (call rl::ConfigureLearnerMath() first).
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/rl/policy_snapshot.h"
#include "core/rl/replay_table.h"
#include "core/rl/sac_learner.h"
#include "core/rl/sac_policy.h"
#include "idl/checkpoint.pb.h"
#include "services/train/learner.h"
#include "workers/rollout/upper_level.h"

namespace btrl::train {

struct RunLearnerOptions {
  rl::SacOptions sac;          // obs_dim, action_dim, widths, rates, reward scale
  int batch_size = 256;
  int64_t buffer_size = 1000000;
  int learning_starts = 100;   // uniform random actions for the first transitions
  int gradient_steps = 1;      // per inserted transition
  int max_policy_lag = 0;      // transitions whose gradient steps may follow the next action
  uint64_t init_seed = 0;      // network initialisation
  uint64_t replay_seed = 0;    // minibatch sampling
  uint64_t update_seed = 0;    // update noise
};

// The learner options of a SAC run: RunSetup's dimensions and seeds with the SAC options.
StatusOr<RunLearnerOptions> LearnerOptionsFor(const TrainOptions& options, const RunSetup& setup);

class RunLearner final : public Learner {
 public:
  explicit RunLearner(const RunLearnerOptions& options);

  const RunLearnerOptions& options() const { return options_; }
  int obs_dim() const override { return options_.sac.obs_dim; }
  int action_dim() const override { return options_.sac.action_dim; }

  // Inserts transition t of training episode `episode` (key (episode, t.index)) and takes the
  // gradient steps due after it. A duplicate key is AlreadyExists and changes nothing; a wrongly
  // sized or non-finite transition is InvalidArgument and changes nothing; a failed gradient step
  // is Internal (the run cannot continue).
  Status Insert(int64_t episode, const rollout::Transition& t) override;
  // Takes the gradient steps owed beyond max_policy_lag - 1 transitions: after each action and at
  // the end of each episode (a no-op at lag 0). Internal when a gradient step fails.
  Status Settle() override;

  // A training action: uniform in [-1, 1] while fewer than learning_starts transitions are in, then
  // a sample of the current policy; both draw from *episode_rng (the episode index is not used).
  Status Explore(Rng& episode_rng, std::span<const float> obs, std::span<float> action);
  Status Explore(int64_t episode, Rng& episode_rng, std::span<const float> obs,
                 std::span<float> action) override {
    return Explore(episode_rng, obs, action);
  }
  // The deterministic action of the current policy.
  Status Greedy(std::span<const float> obs, std::span<float> action) override;
  // The current actor weights, labelled `version`.
  rl::PolicySnapshot Snapshot(int64_t version);
  // A SacPolicy loaded with Snapshot(version).
  StatusOr<std::unique_ptr<FrozenPolicy>> Freeze(int64_t version) override;
  std::optional<rl::PolicySnapshot> Weights(int64_t version) override { return Snapshot(version); }

  int64_t env_steps() const override { return table_.limiter().inserts(); }
  int64_t gradient_steps() const override { return learner_.num_updates(); }
  int64_t duplicates() const { return table_.duplicates(); }
  const rl::ReplayTable& table() const override { return table_; }

  // Checkpoints: the learner's state without the replay rows (those go to the replay log).
  checkpoint::LearnerState Capture() const override;
  // Rows [from, to) of the replay table, serialised for the replay log.
  std::string ReplayRows(int64_t from, int64_t to) const override;
  int64_t replay_row_bytes() const override { return table_.buffer().bytes_per_transition(); }
  // Restores a Capture() with the replay rows the checkpoint needs (its last `capacity` rows).
  Status Restore(const checkpoint::LearnerState& state, std::string_view replay_rows) override;

 private:
  const rl::SacPolicy& CurrentPolicy();
  // Takes gradient steps until at most `owed_transitions` transitions' steps are owed.
  Status TakeSteps(int64_t owed_transitions);

  RunLearnerOptions options_;
  rl::SacLearner learner_;
  rl::ReplayTable table_;
  rl::SacPolicy policy_;
  Rng replay_rng_, update_rng_;
  rl::SacBatch batch_;
};

}  // namespace btrl::train
