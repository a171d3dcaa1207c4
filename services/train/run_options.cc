#include "services/train/run_options.h"

#include "services/config/sweep_config.h"

namespace btrl::train {
namespace {

bool LearnsByBo(const std::string& method) {
  auto m = rollout::FindMethod(method);
  return m.ok() && (*m)->learner_kind() == rollout::LearnerKind::kBayesianOptimisation;
}

}  // namespace

StatusOr<TrainOptions> TrainOptionsFor(const config::SweepConfig& c,
                                              const config::RunSpec& spec) {
  TrainOptions o;
  o.task.name = spec.task;
  o.task.num_actions = spec.num_actions;
  o.task.tree_file = c.tree_file();
  o.task.training_set = c.training_set();
  o.task.flat_budget_observed = c.flat_time_limit() == config::kFlatTimeLimitObserved;
  if (c.has_flat_action_bound()) o.task.flat_action_bound = c.flat_action_bound();
  o.task.bt_budget_observed = c.observe_budget();
  o.method = spec.method;
  o.num_contexts = spec.num_contexts;
  o.one_hot_index = c.one_hot_index();
  BTRL_ASSIGN_OR_RETURN(o.context_order, rollout::ParseContextOrder(c.context_order()));
  o.seed = spec.seed;
  o.episodes = c.episodes();
  o.eval_every = c.evaluation().eval_every();
  o.num_validation = c.evaluation().num_validation();
  o.validation_seed = c.evaluation().validation_seed();
  const config::SacConfig& s = c.sac();
  o.learning_rate = s.learning_rate();
  o.batch_size = s.batch_size();
  o.buffer_size = s.buffer_size();
  o.learning_starts = s.learning_starts();
  o.tau = s.tau();
  o.gamma = s.gamma();
  o.gradient_steps = s.gradient_steps();
  o.max_policy_lag = c.max_policy_lag();
  o.hidden.assign(s.hidden().begin(), s.hidden().end());
  o.reward_scale = s.has_reward_scale() ? s.reward_scale() : 0.0;
  if (LearnsByBo(o.method)) {
    // BT-BO's own budget and order (idl/sweep_config.proto BoConfig); SAC's lag does not apply.
    o.episodes = c.bo().evaluations_per_context() * o.num_contexts;
    o.context_order = rollout::ContextOrder::kCycle;
    o.max_policy_lag = 0;
    o.bo_initial_points = c.bo().initial_points();
  }
  BTRL_RETURN_IF_ERROR(o.Validate());
  return o;
}

StatusOr<TrainOptions> TrainOptionsFromCell(const config::SweepConfig& raw) {
  BTRL_RETURN_IF_ERROR(config::ValidateSweepConfig(raw));
  const config::SweepConfig cell = config::WithDefaults(raw);
  BTRL_ASSIGN_OR_RETURN(std::vector<config::RunSpec> runs, config::ExpandRuns(cell));
  if (runs.size() != 1) {
    return InvalidArgumentError("a run's options must describe exactly one run, this config has " +
                                std::to_string(runs.size()));
  }
  return TrainOptionsFor(cell, runs[0]);
}

config::SweepConfig SweepConfigFor(const TrainOptions& o, int checkpoint_every) {
  config::SweepConfig c;
  c.set_name("btrl train");
  c.set_task(o.task.name);
  c.add_methods(o.method);
  c.add_num_contexts(o.num_contexts);
  c.set_num_seeds(1);
  c.set_base_seed(o.seed);
  if (LearnsByBo(o.method)) {
    // A bt-bo cell states its length per context; `episodes` is for the SAC methods.
    c.mutable_bo()->set_evaluations_per_context(o.num_contexts > 0 ? o.episodes / o.num_contexts : 0);
    c.mutable_bo()->set_initial_points(o.bo_initial_points);
  } else {
    c.set_episodes(o.episodes);
  }
  c.add_num_actions(o.task.num_actions);
  c.set_tree_file(o.task.tree_file);
  if (!o.task.training_set.empty()) c.set_training_set(o.task.training_set);  // unset keeps older fingerprints
  if (o.task.flat_budget_observed) c.set_flat_time_limit(config::kFlatTimeLimitObserved);  // likewise
  if (o.task.flat_action_bound.has_value()) c.set_flat_action_bound(*o.task.flat_action_bound);  // likewise
  if (o.task.bt_budget_observed) c.set_observe_budget(true);  // likewise
  c.mutable_evaluation()->set_eval_every(o.eval_every);
  c.mutable_evaluation()->set_num_validation(o.num_validation);
  c.mutable_evaluation()->set_validation_seed(o.validation_seed);
  config::SacConfig* s = c.mutable_sac();
  s->set_learning_rate(o.learning_rate);
  s->set_batch_size(o.batch_size);
  s->set_buffer_size(o.buffer_size);
  s->set_learning_starts(o.learning_starts);
  s->set_tau(o.tau);
  s->set_gamma(o.gamma);
  s->set_gradient_steps(o.gradient_steps);
  for (int64_t h : o.hidden) s->add_hidden(h);
  if (o.reward_scale > 0) s->set_reward_scale(o.reward_scale);
  c.set_checkpoint_every(checkpoint_every);
  if (o.one_hot_index) c.set_one_hot_index(true);
  c.set_context_order(std::string(rollout::ContextOrderName(o.context_order)));
  if (o.max_policy_lag > 0) c.set_max_policy_lag(o.max_policy_lag);  // lag 0 keeps older fingerprints
  return c;
}

std::string OptionsFingerprint(const TrainOptions& o) {
  config::SweepConfig c = SweepConfigFor(o, 0);
  c.clear_name();
  c.clear_episodes();
  c.mutable_bo()->clear_evaluations_per_context();  // bt-bo's length
  if (c.bo().ByteSizeLong() == 0) c.clear_bo();
  c.clear_checkpoint_every();
  std::string text = config::ToText(c);
  for (char& ch : text) {
    if (ch == '\n') ch = ' ';
  }
  while (!text.empty() && text.back() == ' ') text.pop_back();
  return text;
}

Status CheckCheckpointMatches(const checkpoint::TrainerCheckpoint& c, const TrainOptions& options) {
  if (c.layout_version() != kCheckpointLayoutVersion) {
    return FailedPreconditionError("checkpoint layout version " + std::to_string(c.layout_version()) +
                                   " is not supported (this btrl reads " +
                                   std::to_string(kCheckpointLayoutVersion) + ")");
  }
  if (c.options_fingerprint() != OptionsFingerprint(options)) {
    return FailedPreconditionError("the checkpoint belongs to a run with other options: " +
                                   c.options_fingerprint());
  }
  return Status::Ok();
}

config::RunSpec RunSpecFor(const TrainOptions& o) {
  return {o.task.name, o.method, o.num_contexts,
          o.task.num_actions, 0, o.seed};
}

}  // namespace btrl::train
