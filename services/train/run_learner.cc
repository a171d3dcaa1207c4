#include "services/train/run_learner.h"

#include <cstring>
#include <string>

#include "core/common/logging.h"
#include "services/train/learner_state.h"

namespace btrl::train {
namespace {

std::string TensorBytes(const at::Tensor& t) {
  return std::string(reinterpret_cast<const char*>(t.data_ptr<float>()), t.numel() * sizeof(float));
}

Status LoadTensor(const std::string& bytes, at::Tensor& t, const char* what) {
  if (bytes.size() != static_cast<size_t>(t.numel()) * sizeof(float)) {
    return DataLossError(std::string("checkpoint ") + what + " has " + std::to_string(bytes.size()) +
                         " bytes, expected " + std::to_string(t.numel() * sizeof(float)));
  }
  std::memcpy(t.data_ptr<float>(), bytes.data(), bytes.size());
  return Status::Ok();
}

void SaveAdam(rl::Adam& a, checkpoint::AdamState* out) {
  out->set_step(a.step_count());
  out->set_exp_avg(TensorBytes(a.exp_avg()));
  out->set_exp_avg_sq(TensorBytes(a.exp_avg_sq()));
}

Status LoadAdam(const checkpoint::AdamState& s, rl::Adam& a, const char* what) {
  BTRL_RETURN_IF_ERROR(LoadTensor(s.exp_avg(), a.exp_avg(), what));
  BTRL_RETURN_IF_ERROR(LoadTensor(s.exp_avg_sq(), a.exp_avg_sq(), what));
  a.set_step_count(s.step());
  return Status::Ok();
}

}  // namespace

StatusOr<RunLearnerOptions> LearnerOptionsFor(const TrainOptions& o, const RunSetup& setup) {
  RunLearnerOptions l;
  l.sac.obs_dim = setup.obs_dim;
  l.sac.action_dim = setup.action_dim;
  l.sac.hidden = o.hidden;
  l.sac.learning_rate = o.learning_rate;
  l.sac.tau = o.tau;
  l.sac.gamma = o.gamma;
  l.sac.reward_scale = setup.reward_scale;
  BTRL_RETURN_IF_ERROR(l.sac.Validate());
  l.batch_size = o.batch_size;
  l.buffer_size = o.buffer_size;
  l.learning_starts = o.learning_starts;
  l.gradient_steps = o.gradient_steps;
  l.max_policy_lag = o.max_policy_lag;
  l.init_seed = setup.plan.seeds.init;
  l.replay_seed = setup.plan.seeds.replay;
  l.update_seed = setup.plan.seeds.update;
  return l;
}

RunLearner::RunLearner(const RunLearnerOptions& o)
    : options_(o),
      learner_(o.sac, o.init_seed),
      table_(o.sac.obs_dim, o.sac.action_dim, o.buffer_size,
             rl::RateLimiter::Sb3(o.learning_starts, o.gradient_steps, o.max_policy_lag)),
      policy_(learner_.NewPolicy()),
      replay_rng_(o.replay_seed),
      update_rng_(o.update_seed) {}

Status RunLearner::Insert(int64_t episode, const rollout::Transition& t) {
  if (static_cast<int>(t.obs.size()) != obs_dim() || static_cast<int>(t.next_obs.size()) != obs_dim() ||
      static_cast<int>(t.action.size()) != action_dim()) {
    return InvalidArgumentError("transition (episode " + std::to_string(episode) + ", index " +
                                std::to_string(t.index) + ") has obs/action/next_obs sizes " +
                                std::to_string(t.obs.size()) + "/" + std::to_string(t.action.size()) +
                                "/" + std::to_string(t.next_obs.size()) + ", the run takes " +
                                std::to_string(obs_dim()) + "/" + std::to_string(action_dim()));
  }
  Status s = table_.Insert({episode, t.index}, t.obs, t.action, static_cast<float>(t.reward), t.next_obs,
                           t.terminal);
  if (!s.ok()) {
    return s.WithContext("episode " + std::to_string(episode) + ", transition " +
                         std::to_string(env_steps() + 1));
  }
  if (Status steps = TakeSteps(options_.max_policy_lag); !steps.ok()) {
    return steps.WithContext("training stopped in episode " + std::to_string(episode) + " at transition " +
                             std::to_string(env_steps()));
  }
  return Status::Ok();
}

Status RunLearner::Settle() {
  if (options_.max_policy_lag == 0) return Status::Ok();
  if (Status steps = TakeSteps(options_.max_policy_lag - 1); !steps.ok()) {
    return steps.WithContext("training stopped at transition " + std::to_string(env_steps()));
  }
  return Status::Ok();
}

Status RunLearner::TakeSteps(int64_t owed_transitions) {
  const int64_t keep = owed_transitions * options_.gradient_steps;
  while (table_.limiter().SamplesAllowed() > keep) {
    table_.Sample(options_.batch_size, replay_rng_, &batch_);
    auto stats = learner_.Update(batch_, update_rng_);
    if (!stats.ok()) return stats.status();
  }
  return Status::Ok();
}

const rl::SacPolicy& RunLearner::CurrentPolicy() {
  if (policy_.version() != learner_.num_updates()) learner_.SyncPolicy(&policy_);
  return policy_;
}

Status RunLearner::Explore(Rng& episode_rng, std::span<const float> obs, std::span<float> action) {
  if (env_steps() < options_.learning_starts) {
    if (static_cast<int>(action.size()) != action_dim()) {
      return InvalidArgumentError("RunLearner::Explore: action has " + std::to_string(action.size()) +
                                  " values, the run takes " + std::to_string(action_dim()));
    }
    for (float& a : action) a = static_cast<float>(episode_rng.Uniform(-1.0, 1.0));
    return Status::Ok();
  }
  return CurrentPolicy().Act(obs, /*deterministic=*/false, &episode_rng, action);
}

Status RunLearner::Greedy(std::span<const float> obs, std::span<float> action) {
  return CurrentPolicy().Act(obs, /*deterministic=*/true, nullptr, action);
}

rl::PolicySnapshot RunLearner::Snapshot(int64_t version) {
  rl::PolicySnapshot s = CurrentPolicy().Snapshot();
  s.version = version;
  return s;
}

namespace {

class FrozenSacPolicy final : public FrozenPolicy {
 public:
  explicit FrozenSacPolicy(std::unique_ptr<rl::SacPolicy> policy) : policy_(std::move(policy)) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    return policy_->Act(obs, /*deterministic=*/true, nullptr, action);
  }

 private:
  std::unique_ptr<rl::SacPolicy> policy_;
};

}  // namespace

StatusOr<std::unique_ptr<FrozenPolicy>> RunLearner::Freeze(int64_t version) {
  const rl::PolicySnapshot snap = Snapshot(version);
  auto p = std::make_unique<rl::SacPolicy>(snap.obs_dim, snap.action_dim, snap.hidden, snap.log_std_min,
                                           snap.log_std_max);
  BTRL_RETURN_IF_ERROR(p->Load(snap));
  return std::unique_ptr<FrozenPolicy>(new FrozenSacPolicy(std::move(p)));
}

checkpoint::LearnerState RunLearner::Capture() const {
  checkpoint::LearnerState c;
  rl::SacLearner& l = const_cast<rl::SacLearner&>(learner_);
  checkpoint::SacState* s = c.mutable_sac();
  s->set_obs_dim(l.options().obs_dim);
  s->set_action_dim(l.options().action_dim);
  for (int64_t h : l.options().hidden) s->add_hidden(h);
  s->set_actor(TensorBytes(l.actor().params()));
  s->set_critics(TensorBytes(l.critic_params()));
  s->set_targets(TensorBytes(l.target_params()));
  SaveAdam(l.actor_optimizer(), s->mutable_actor_adam());
  SaveAdam(l.critic_optimizer(), s->mutable_critic_adam());
  const rl::ScalarAdam& ea = l.ent_coef_optimizer();
  s->mutable_ent_coef_adam()->set_step(ea.step);
  s->mutable_ent_coef_adam()->set_exp_avg(ea.m);
  s->mutable_ent_coef_adam()->set_exp_avg_sq(ea.v);
  s->set_log_ent_coef(l.log_ent_coef());
  s->set_num_updates(l.num_updates());
  SaveRng(replay_rng_, c.mutable_replay_rng());
  SaveRng(update_rng_, c.mutable_update_rng());
  CaptureReplayTable(table_, &c);
  return c;
}

std::string RunLearner::ReplayRows(int64_t from, int64_t to) const {
  return SerializeReplayRows(table_.buffer(), from, to);
}

Status RunLearner::Restore(const checkpoint::LearnerState& c, std::string_view replay_rows) {
  if (c.has_bo()) return DataLossError("the checkpoint is a BT-BO learner's; this run learns with SAC");
  rl::SacLearner& l = learner_;
  const checkpoint::SacState& s = c.sac();
  if (s.obs_dim() != l.options().obs_dim || s.action_dim() != l.options().action_dim) {
    return DataLossError("checkpoint network shapes do not match the run");
  }
  BTRL_RETURN_IF_ERROR(LoadTensor(s.actor(), l.actor().params(), "actor"));
  BTRL_RETURN_IF_ERROR(LoadTensor(s.critics(), l.critic_params(), "critics"));
  BTRL_RETURN_IF_ERROR(LoadTensor(s.targets(), l.target_params(), "target critics"));
  BTRL_RETURN_IF_ERROR(LoadAdam(s.actor_adam(), l.actor_optimizer(), "actor optimiser"));
  BTRL_RETURN_IF_ERROR(LoadAdam(s.critic_adam(), l.critic_optimizer(), "critic optimiser"));
  rl::ScalarAdam& ea = l.ent_coef_optimizer();
  ea.step = s.ent_coef_adam().step();
  ea.m = s.ent_coef_adam().exp_avg();
  ea.v = s.ent_coef_adam().exp_avg_sq();
  l.log_ent_coef() = s.log_ent_coef();
  l.set_num_updates(s.num_updates());
  BTRL_RETURN_IF_ERROR(LoadRng(c.replay_rng(), &replay_rng_, "replay"));
  BTRL_RETURN_IF_ERROR(LoadRng(c.update_rng(), &update_rng_, "update"));

  BTRL_RETURN_IF_ERROR(RestoreReplayTable(c, replay_rows, &table_));
  learner_.SyncPolicy(&policy_);
  return Status::Ok();
}

}  // namespace btrl::train
