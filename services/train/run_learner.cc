#include "services/train/run_learner.h"

#include <cstring>
#include <string>

#include "core/common/logging.h"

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

void SaveRng(const Rng& r, checkpoint::RngState* out) {
  out->set_seed(r.seed());
  out->clear_words();
  for (uint64_t w : r.Save()) out->add_words(w);
}

Status LoadRng(const checkpoint::RngState& s, Rng* r, const char* what) {
  if (s.words_size() != 4) return DataLossError(std::string("checkpoint ") + what + " stream is malformed");
  Rng::State st;
  for (int i = 0; i < 4; ++i) st[i] = s.words(i);
  r->Restore(s.seed(), st);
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
  const rl::ReplayBuffer& rb = table_.buffer();
  c.mutable_replay()->set_obs_dim(rb.obs_dim());
  c.mutable_replay()->set_action_dim(rb.action_dim());
  c.mutable_replay()->set_capacity(rb.capacity());
  c.mutable_replay()->set_total_added(rb.total_added());
  c.set_limiter_inserts(table_.limiter().inserts());
  c.set_limiter_samples(table_.limiter().samples());
  c.set_last_key_episode(table_.last_key().episode);
  c.set_last_key_index(table_.last_key().index);
  return c;
}

std::string RunLearner::ReplayRows(int64_t from, int64_t to) const {
  const rl::ReplayBuffer& rb = table_.buffer();
  const int64_t floats = rb.floats_per_row();
  std::string out;
  out.resize(static_cast<size_t>((to - from) * rb.bytes_per_transition()));
  std::vector<float> row(floats);
  char* p = out.data();
  for (int64_t k = from; k < to; ++k) {
    bool terminal = false;
    rb.ReadRow(k, row.data(), &terminal);
    std::memcpy(p, row.data(), floats * sizeof(float));
    p[floats * sizeof(float)] = terminal ? 1 : 0;
    p += rb.bytes_per_transition();
  }
  return out;
}

Status RunLearner::Restore(const checkpoint::LearnerState& c, std::string_view replay_rows) {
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

  rl::ReplayBuffer& rb = table_.buffer();
  const checkpoint::ReplayState& r = c.replay();
  if (r.obs_dim() != rb.obs_dim() || r.action_dim() != rb.action_dim() || r.capacity() != rb.capacity()) {
    return DataLossError("checkpoint replay buffer shape does not match the run");
  }
  const int64_t total = r.total_added();
  const int64_t first = std::max<int64_t>(0, total - rb.capacity());
  const int64_t row_bytes = rb.bytes_per_transition();
  if (static_cast<int64_t>(replay_rows.size()) != (total - first) * row_bytes) {
    return DataLossError("replay log holds " + std::to_string(replay_rows.size() / row_bytes) +
                         " rows, the checkpoint needs " + std::to_string(total - first));
  }
  rb.Clear();
  std::vector<float> row(rb.floats_per_row());
  for (int64_t k = first; k < total; ++k) {
    const char* p = replay_rows.data() + (k - first) * row_bytes;
    std::memcpy(row.data(), p, row.size() * sizeof(float));
    rb.WriteRow(k, row.data(), p[row.size() * sizeof(float)] != 0);
  }
  rb.SetTotalAdded(total);
  table_.limiter().Restore(c.limiter_inserts(), c.limiter_samples());
  table_.set_last_key({c.last_key_episode(), c.last_key_index()});
  learner_.SyncPolicy(&policy_);
  return Status::Ok();
}

}  // namespace btrl::train
