// Learner: a run's learning side behind one interface, so the in-process Trainer
// (services/train/trainer.h) and the learner service's RunServer (services/learner/run_server.h)
// drive every method the same way. Two implementations: RunLearner (SAC from a replay buffer:
// bt-sac, bt-sac-episode, sac) and BoLearner (BT-BO: a Bayesian optimiser per training context).
// NewLearner picks one by the method's rollout::LearnerKind.
//
// The drivers keep one order: before each training action Explore (then Settle), for each
// completed transition Insert, at each episode end Settle; Greedy acts with the current policy;
// Freeze(v) keeps the policy at evaluation version v (training episodes done) for evaluation
// requests that arrive later. Driven in the same order, a learner produces the same numbers
// wherever it runs.
//
// Checkpoints: Capture() is the learner's state without the transitions it keeps (the replay
// rows, which go to the replay log beside it); Restore() takes both back. Every learner keeps its
// transitions in a ReplayTable (BT-BO's holds its evaluations), keyed (episode, index), so a
// transition delivered twice is AlreadyExists and stored once.
//
// Thread safety: none; one thread drives a learner (call rl::ConfigureLearnerMath() first).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/rl/policy_snapshot.h"
#include "core/rl/replay_table.h"
#include "idl/checkpoint.pb.h"
#include "services/train/run_setup.h"
#include "workers/rollout/upper_level.h"

namespace btrl::train {

// A learner's policy frozen at one evaluation version: deterministic actions only.
class FrozenPolicy {
 public:
  virtual ~FrozenPolicy() = default;
  virtual Status Act(std::span<const float> obs, std::span<float> action) = 0;
};

class Learner {
 public:
  virtual ~Learner() = default;

  virtual int obs_dim() const = 0;
  virtual int action_dim() const = 0;

  // A training action in [-1, 1] for the decision with observation `obs` of training episode
  // `episode`; a stochastic learner draws from *episode_rng (RunPlan::ExploreStream(episode)).
  virtual Status Explore(int64_t episode, Rng& episode_rng, std::span<const float> obs,
                         std::span<float> action) = 0;
  // The deterministic action of the current policy.
  virtual Status Greedy(std::span<const float> obs, std::span<float> action) = 0;
  // Inserts transition t of training episode `episode` (key (episode, t.index)) and learns from
  // it. A duplicate key is AlreadyExists and changes nothing; a wrongly sized or non-finite
  // transition is InvalidArgument and changes nothing; a failed update is Internal (the run cannot
  // continue).
  virtual Status Insert(int64_t episode, const rollout::Transition& t) = 0;
  // Learning owed past an action (SAC's max_policy_lag; a no-op for the others).
  virtual Status Settle() = 0;

  // The current policy kept for evaluation version `version`.
  virtual StatusOr<std::unique_ptr<FrozenPolicy>> Freeze(int64_t version) = 0;
  // The policy's network weights labelled `version`, for learners that have a network (SAC);
  // nullopt otherwise.
  virtual std::optional<rl::PolicySnapshot> Weights(int64_t version) = 0;

  virtual int64_t env_steps() const = 0;       // transitions inserted (duplicates not counted)
  virtual int64_t gradient_steps() const = 0;  // SAC updates (0 for BT-BO)
  virtual const rl::ReplayTable& table() const = 0;

  virtual checkpoint::LearnerState Capture() const = 0;
  // Rows [from, to) of the replay table in the replay log's byte layout (replay_log.h).
  virtual std::string ReplayRows(int64_t from, int64_t to) const = 0;
  virtual int64_t replay_row_bytes() const = 0;
  // Restores a Capture() with the replay rows it needs (its last `capacity` rows). DataLoss on a
  // state of another learner kind or shape.
  virtual Status Restore(const checkpoint::LearnerState& state, std::string_view replay_rows) = 0;
};

// The learner of a run: RunLearner for rollout::LearnerKind::kSac methods, BoLearner for
// kBayesianOptimisation, configured from the options and the setup's dimensions and seeds.
StatusOr<std::unique_ptr<Learner>> NewLearner(const TrainOptions& options, const RunSetup& setup);

}  // namespace btrl::train
