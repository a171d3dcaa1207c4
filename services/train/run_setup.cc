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
  return rollout::FindMethod(method).status();
}

StatusOr<RunSetup> BuildRunSetup(const TrainOptions& o) {
  BTRL_RETURN_IF_ERROR(o.Validate());
  RunSetup r;
  BTRL_ASSIGN_OR_RETURN(r.method, rollout::FindMethod(o.method));
  BTRL_ASSIGN_OR_RETURN(r.task, sim::MakeTask(o.task));
  BTRL_RETURN_IF_ERROR(r.method->Supports(*r.task));
  BTRL_ASSIGN_OR_RETURN(r.plan, rollout::MakeRunPlan(*r.task, o.seed, o.num_contexts,
                                                     o.num_validation, o.validation_seed,
                                                     o.context_order));
  BTRL_ASSIGN_OR_RETURN(auto probe, r.method->NewActor(*r.task, {.one_hot_index = o.one_hot_index}));
  r.obs_dim = probe->obs_dim();
  r.action_dim = probe->action_dim();
  r.reward_scale = o.reward_scale > 0 ? o.reward_scale : r.task->reward_scale();
  return r;
}

}  // namespace btrl::train
