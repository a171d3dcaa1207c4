#include "services/train/run_setup.h"

#include <cmath>

#include "workers/sim/task.h"

namespace btrl::train {

Status TrainOptions::Validate() const {
  if (num_contexts < 1 || num_contexts > 1000) {
    return InvalidArgumentError("contexts must be in 1..1000, got " + std::to_string(num_contexts));
  }
  if (episodes < 0) return InvalidArgumentError("episodes must be >= 0");
  if (eval_every < 0) return InvalidArgumentError("eval_every must be >= 0");
  if (num_validation < 0) return InvalidArgumentError("num_validation must be >= 0");
  if (batch_size < 1) return InvalidArgumentError("batch_size must be >= 1");
  if (buffer_size < 1) return InvalidArgumentError("buffer_size must be >= 1");
  if (learning_starts < 0) return InvalidArgumentError("learning_starts must be >= 0");
  if (gradient_steps < 0) return InvalidArgumentError("gradient_steps must be >= 0");
  if (max_policy_lag < 0 || max_policy_lag > 1000) {
    return InvalidArgumentError("max_policy_lag " + std::to_string(max_policy_lag) + " is out of range 0..1000");
  }
  if (reward_scale < 0 || !std::isfinite(reward_scale)) {
    return InvalidArgumentError("reward_scale must be a positive number (0: the task's default)");
  }
  BTRL_ASSIGN_OR_RETURN(const rollout::Method* m, rollout::FindMethod(method));
  if (m->learner_kind() == rollout::LearnerKind::kBayesianOptimisation) {
    if (bo_initial_points < 2 || bo_initial_points > 1000) {
      return InvalidArgumentError(method + ": initial points must be in 2..1000, got " +
                                  std::to_string(bo_initial_points));
    }
    if (context_order != rollout::ContextOrder::kCycle) {
      return InvalidArgumentError(method + " evaluates its training contexts in turn: the context order must "
                                  "be cycle, not " + std::string(rollout::ContextOrderName(context_order)));
    }
    if (episodes % num_contexts != 0) {
      return InvalidArgumentError(method + ": episodes (" + std::to_string(episodes) +
                                  ") must be a multiple of the number of contexts (" +
                                  std::to_string(num_contexts) + "): each context gets episodes / " +
                                  std::to_string(num_contexts) + " evaluations (" +
                                  std::to_string(kBoEvaluationsPerContext) + " by default: episodes " +
                                  std::to_string(BoDefaultEpisodes(num_contexts)) + ")");
    }
    if (max_policy_lag != 0) {
      return InvalidArgumentError(method + " takes no gradient steps: max_policy_lag must be 0, got " +
                                  std::to_string(max_policy_lag));
    }
  }
  return Status::Ok();
}

StatusOr<RunSetup> BuildRunSetup(const TrainOptions& o) {
  BTRL_RETURN_IF_ERROR(o.Validate());
  RunSetup r;
  BTRL_ASSIGN_OR_RETURN(r.method, rollout::FindMethod(o.method));
  // The validation set is not a set of the task's own: the task samples, the plan then trains on
  // what it validates on.
  rollout::TaskOptions task_options = o.task;
  const bool on_validation = task_options.training_set == kValidationTrainingSet;
  if (on_validation) task_options.training_set.clear();
  BTRL_ASSIGN_OR_RETURN(r.task, sim::MakeTask(task_options));
  BTRL_RETURN_IF_ERROR(r.method->Supports(*r.task));
  if (on_validation) {
    if (r.task->fixed_contexts().has_value()) {
      return InvalidArgumentError("training set '" + o.task.training_set + "': task " + r.task->name() +
                                  " trains on named sets of its own, not on its validation list");
    }
    if (o.num_contexts != o.num_validation) {
      return InvalidArgumentError("training set '" + o.task.training_set + "' trains on the " +
                                  std::to_string(o.num_validation) +
                                  " validation contexts: the number of contexts must be " +
                                  std::to_string(o.num_validation) + ", got " + std::to_string(o.num_contexts));
    }
  }
  BTRL_ASSIGN_OR_RETURN(r.plan, rollout::MakeRunPlan(*r.task, o.seed, o.num_contexts,
                                                     o.num_validation, o.validation_seed,
                                                     o.context_order));
  if (on_validation) r.plan.training = r.plan.validation;
  BTRL_ASSIGN_OR_RETURN(auto probe, r.method->NewActor(*r.task, {.one_hot_index = o.one_hot_index}));
  r.obs_dim = probe->obs_dim();
  r.action_dim = probe->action_dim();
  r.reward_scale = o.reward_scale > 0 ? o.reward_scale : r.task->reward_scale();
  return r;
}

}  // namespace btrl::train
