// TrainOptions and RunSetup: what one run is (task, method, training-set size, seed, budgets, SAC
// and BT-BO hyper-parameters) and what follows from it before any learning — the task and method
// objects, the run's contexts and seeds (rollout::RunPlan), the policy's dimensions. No LibTorch
// here: the scheduler and the workers build the same setup as the learner without linking it.
//
// Training on the validation set (Table 1's last rows): TaskOptions::training_set =
// kValidationTrainingSet on a task that samples its contexts (obstacle2d) makes the run's training
// contexts the validation contexts themselves (num_contexts must equal num_validation); tasks with
// named sets (pivoting) refuse it.
//
// Thread safety: values and pure functions.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "services/config/sweep_config.h"
#include "workers/rollout/method.h"
#include "workers/rollout/run_plan.h"
#include "workers/rollout/task.h"

namespace btrl::train {

using rollout::kValidationSeed;

// TaskOptions::training_set value: train on the validation contexts.
using config::kValidationTrainingSet;
// BT-BO's default budget (SPEC.md §3): evaluations per training context.
inline constexpr int kBoEvaluationsPerContext = 200;

struct TrainOptions {
  rollout::TaskOptions task;  // task name, K, optional tree file
  std::string method = "bt-sac";  // a rollout::FindMethod name
  bool one_hot_index = false; // bt-sac: AN index i one-hot instead of a scalar (SPEC.md §2.1)
  int num_contexts = 20;      // training contexts, Latin hypercube
  // Per-episode context; bt-bo requires kCycle (each context evaluated in turn).
  rollout::ContextOrder context_order = rollout::ContextOrder::kUniform;
  int64_t seed = 0;           // every random stream of the run derives from it
  int episodes = 2000;        // training episodes (bt-bo: a multiple of num_contexts, evaluations
                              // per context x num_contexts; kBoEvaluationsPerContext by default)
  int eval_every = 20;        // training episodes between learning-curve points (0: none)
  int num_validation = 20;    // validation contexts
  uint64_t validation_seed = kValidationSeed;
  // SAC, Stable-Baselines3 defaults (SPEC.md §3).
  double learning_rate = 3e-4;
  int batch_size = 256;
  int64_t buffer_size = 1000000;
  int learning_starts = 100;  // uniform random actions for the first transitions
  double tau = 0.005;
  double gamma = 0.99;
  int gradient_steps = 1;     // per transition
  int max_policy_lag = 0;     // transitions whose gradient steps may follow the next action
  std::vector<int64_t> hidden = {256, 256};
  double reward_scale = 0;    // 0: the task's default (obstacle2d: 0.01)
  // BT-BO (SPEC.md §3).
  int bo_initial_points = 10; // Latin-hypercube points per context before the first GP

  // bt-bo's episodes for n contexts: kBoEvaluationsPerContext per context.
  static int BoDefaultEpisodes(int num_contexts) { return kBoEvaluationsPerContext * num_contexts; }

  // Names the first bad field (ranges, an unknown method, bt-bo's budget and order rules).
  Status Validate() const;
};

struct RunSetup {
  std::unique_ptr<rollout::Task> task;
  const rollout::Method* method = nullptr;
  rollout::RunPlan plan;
  int obs_dim = 0, action_dim = 0;
  double reward_scale = 0;  // the options' or the task's
};
// Validates the options, loads the task, checks the method supports it and derives the plan.
StatusOr<RunSetup> BuildRunSetup(const TrainOptions& options);

}  // namespace btrl::train
