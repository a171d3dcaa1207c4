// Trainer: one run — one (task, method, training-set size, seed) cell of a sweep — in one process,
// wired from the same components the distributed service runs in separate processes (Acme's
// pattern): an actor (the method's EpisodeActor over the task's world) whose transitions go to the
// run's Learner (services/train/learner.h: SAC's RunLearner — replay table + rate limiter + SAC —
// or BT-BO's BoLearner), and an evaluator running the deterministic policy on the training
// contexts every eval_every episodes (the learning curve) and on the validation contexts at the
// end (SPEC.md §2, §3).
//
// The order of calls is SB3's: act, step the world, insert the transition and take its gradient
// step, act again — so an action always uses the weights after every earlier transition's update.
// The learner service (max_policy_lag 0) keeps exactly this order across processes and gives the
// same numbers.
//
// Randomness: every stream derives from the seed (rollout::RunPlan); episode streams depend only
// on (seed, episode). The same options give byte-identical results; a checkpoint resumes exactly.
// Thread safety: none; one trainer per thread (call rl::ConfigureLearnerMath() first).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "core/tasks/context.h"
#include "core/tasks/outcome.h"
#include "services/train/learner.h"
#include "services/train/learning_curve.h"
#include "services/train/run_learner.h"
#include "services/train/run_setup.h"
#include "workers/rollout/evaluation.h"
#include "workers/rollout/method.h"
#include "workers/rollout/run_plan.h"
#include "workers/rollout/task.h"

namespace btrl::train {

using rollout::ContextResult;
using rollout::Evaluation;

struct EpisodeRecord {
  int episode = 0;            // 0-based training episode index
  int context_index = 0;      // into training_contexts()
  double episode_return = 0;  // unscaled
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int steps = 0;              // way-points
  int transitions = 0;        // transitions this episode added to the buffer
  int64_t env_steps = 0;      // transitions so far in the run
  int64_t gradient_steps = 0; // updates so far in the run
};

class TrainerObserver {
 public:
  virtual ~TrainerObserver() = default;
  virtual void OnEpisode(const EpisodeRecord& e) {}
  virtual void OnCurvePoint(const CurvePoint& p) {}
};

class Trainer {
 public:
  static StatusOr<std::unique_ptr<Trainer>> Create(const TrainOptions& options);
  ~Trainer();

  const TrainOptions& options() const { return options_; }
  const rollout::Task& task() const { return *run_.task; }
  const RunSetup& setup() const { return run_; }
  const rollout::RunPlan& plan() const { return run_.plan; }
  const rollout::SeedPlan& seeds() const { return run_.plan.seeds; }
  const std::vector<tasks::Context>& training_contexts() const { return run_.plan.training; }
  const std::vector<tasks::Context>& validation_contexts() const { return run_.plan.validation; }
  int obs_dim() const { return run_.obs_dim; }
  int action_dim() const { return run_.action_dim; }

  // One training episode; after every eval_every-th it evaluates a learning-curve point.
  Status TrainEpisode(TrainerObserver* observer);
  // TrainEpisode until options().episodes are done (the first curve point, at episode 0, included).
  Status TrainAll(TrainerObserver* observer);
  // Deterministic policy, one episode per context.
  StatusOr<Evaluation> Evaluate(const std::vector<tasks::Context>& contexts);

  int episodes_done() const { return episodes_done_; }
  int64_t env_steps() const { return learner_->env_steps(); }
  const std::vector<CurvePoint>& curve() const { return curve_; }

  // State for checkpoints (trainer_checkpoint.h).
  Learner& learner() { return *learner_; }
  const Learner& learner() const { return *learner_; }
  void RestoreProgress(int episodes_done, std::vector<CurvePoint> curve);

 private:
  class ExplorePolicy;
  class GreedyPolicy;
  class LearnerSink;
  Trainer() = default;
  Status MaybeEvaluateCurve(TrainerObserver* observer);

  TrainOptions options_;
  RunSetup run_;
  std::unique_ptr<rollout::EpisodeActor> actor_;
  std::unique_ptr<Learner> learner_;
  int episodes_done_ = 0;
  std::vector<CurvePoint> curve_;
};

}  // namespace btrl::train
