#include "services/train/trainer_checkpoint.h"

#include <cstring>
#include <sstream>

#include "core/rl/replay_buffer.h"
#include "core/rl/sac_learner.h"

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

std::string OptionsFingerprint(const TrainOptions& o) {
  std::ostringstream os;
  os.precision(17);
  os << "task=" << o.task.name << ";K=" << o.task.num_actions << ";tree=" << o.task.tree_file
     << ";method=" << MethodName(o.method) << (o.one_hot_index ? ";index=one-hot" : "") << ";contexts=" << o.num_contexts << ";seed=" << o.seed
     << ";eval_every=" << o.eval_every << ";validation=" << o.num_validation
     << ";validation_seed=" << o.validation_seed << ";lr=" << o.learning_rate
     << ";batch=" << o.batch_size << ";buffer=" << o.buffer_size
     << ";learning_starts=" << o.learning_starts << ";tau=" << o.tau << ";gamma=" << o.gamma
     << ";gradient_steps=" << o.gradient_steps << ";reward_scale=" << o.reward_scale << ";hidden=";
  for (int64_t h : o.hidden) os << h << ",";
  return os.str();
}

checkpoint::TrainerCheckpoint CaptureCheckpoint(Trainer& t) {
  checkpoint::TrainerCheckpoint c;
  c.set_layout_version(kCheckpointLayoutVersion);
  c.set_options_fingerprint(OptionsFingerprint(t.options()));
  c.set_episodes_done(t.episodes_done());
  c.set_env_steps(t.env_steps());
  rl::SacLearner& l = t.learner();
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
  SaveRng(t.episode_rng(), c.mutable_episode_rng());
  SaveRng(t.explore_rng(), c.mutable_explore_rng());
  SaveRng(t.replay_rng(), c.mutable_replay_rng());
  SaveRng(t.update_rng(), c.mutable_update_rng());
  const rl::ReplayBuffer& rb = t.replay();
  c.mutable_replay()->set_obs_dim(rb.obs_dim());
  c.mutable_replay()->set_action_dim(rb.action_dim());
  c.mutable_replay()->set_capacity(rb.capacity());
  c.mutable_replay()->set_total_added(rb.total_added());
  for (const CurvePoint& p : t.curve()) {
    checkpoint::CurvePoint* q = c.add_curve();
    q->set_episode(p.episode);
    q->set_mean_return(p.mean_return);
    q->set_collisions(p.collisions);
    q->set_successes(p.successes);
  }
  return c;
}

int64_t ReplayRowSize(const Trainer& t) {
  return const_cast<Trainer&>(t).replay().bytes_per_transition();
}

std::string ReplayRowBytes(const Trainer& t, int64_t from, int64_t to) {
  const rl::ReplayBuffer& rb = const_cast<Trainer&>(t).replay();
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

Status RestoreCheckpoint(const checkpoint::TrainerCheckpoint& c, std::string_view replay_rows,
                         Trainer* t) {
  if (c.layout_version() != kCheckpointLayoutVersion) {
    return FailedPreconditionError("checkpoint layout version " + std::to_string(c.layout_version()) +
                                   " is not supported (this btrl reads " +
                                   std::to_string(kCheckpointLayoutVersion) + ")");
  }
  if (c.options_fingerprint() != OptionsFingerprint(t->options())) {
    return FailedPreconditionError("the checkpoint belongs to a run with other options: " +
                                   c.options_fingerprint());
  }
  rl::SacLearner& l = t->learner();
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
  BTRL_RETURN_IF_ERROR(LoadRng(c.episode_rng(), &t->episode_rng(), "episode"));
  BTRL_RETURN_IF_ERROR(LoadRng(c.explore_rng(), &t->explore_rng(), "explore"));
  BTRL_RETURN_IF_ERROR(LoadRng(c.replay_rng(), &t->replay_rng(), "replay"));
  BTRL_RETURN_IF_ERROR(LoadRng(c.update_rng(), &t->update_rng(), "update"));

  rl::ReplayBuffer& rb = t->replay();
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

  std::vector<CurvePoint> curve;
  for (const checkpoint::CurvePoint& q : c.curve()) {
    curve.push_back({q.episode(), q.mean_return(), q.collisions(), q.successes()});
  }
  t->RestoreProgress(c.episodes_done(), c.env_steps(), std::move(curve));
  return Status::Ok();
}

}  // namespace btrl::train
