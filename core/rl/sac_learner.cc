#include "core/rl/sac_learner.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/common/logging.h"
#include "core/rl/kernels.h"
#include "core/rl/squashed_gaussian.h"

namespace btrl::rl {
namespace {

std::vector<int64_t> Sizes(int64_t in, const std::vector<int64_t>& hidden, int64_t out) {
  std::vector<int64_t> s{in};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(out);
  return s;
}

}  // namespace

Status SacOptions::Validate() const {
  if (obs_dim <= 0) return InvalidArgumentError("sac.obs_dim must be positive");
  if (action_dim <= 0) return InvalidArgumentError("sac.action_dim must be positive");
  if (hidden.empty()) return InvalidArgumentError("sac.hidden needs at least one layer");
  for (int64_t h : hidden) {
    if (h <= 0) return InvalidArgumentError("sac.hidden widths must be positive");
  }
  if (!(learning_rate > 0)) return InvalidArgumentError("sac.learning_rate must be > 0");
  if (!(tau > 0 && tau <= 1)) return InvalidArgumentError("sac.tau must be in (0, 1]");
  if (!(gamma >= 0 && gamma <= 1)) return InvalidArgumentError("sac.gamma must be in [0, 1]");
  if (!(reward_scale > 0) || !std::isfinite(reward_scale)) {
    return InvalidArgumentError("sac.reward_scale must be a positive finite number");
  }
  if (!(init_ent_coef > 0)) return InvalidArgumentError("sac.init_ent_coef must be > 0");
  if (!(log_std_min < log_std_max)) return InvalidArgumentError("sac.log_std_min must be < log_std_max");
  if (target_update_interval <= 0) return InvalidArgumentError("sac.target_update_interval must be >= 1");
  return Status::Ok();
}

SacLearner::SacLearner(const SacOptions& options, uint64_t init_seed) : options_(options) {
  BTRL_CHECK(options_.Validate().ok()) << options_.Validate();
  target_entropy_ = std::isnan(options_.target_entropy) ? -static_cast<float>(options_.action_dim)
                                                        : static_cast<float>(options_.target_entropy);
  const int64_t obs = options_.obs_dim, act = options_.action_dim;
  Rng init(init_seed);
  actor_ = std::make_unique<Mlp>(Sizes(obs, options_.hidden, 2 * act));  // head: [mean | log std]
  Rng actor_rng = init.Derive({"actor"});
  actor_->InitLikeTorchLinear(actor_rng);

  const std::vector<int64_t> qsizes = Sizes(obs + act, options_.hidden, 1);
  const int64_t qn = Mlp::NumParams(qsizes);
  critic_params_ = at::zeros({2 * qn}, at::kFloat);
  critic_grads_ = at::zeros({2 * qn}, at::kFloat);
  target_params_ = at::zeros({2 * qn}, at::kFloat);
  target_grads_ = at::zeros({2 * qn}, at::kFloat);  // never written: targets are not trained
  for (int k = 0; k < 2; ++k) {
    critics_[k] = std::make_unique<Mlp>(qsizes, critic_params_.narrow(0, k * qn, qn),
                                        critic_grads_.narrow(0, k * qn, qn));
    targets_[k] = std::make_unique<Mlp>(qsizes, target_params_.narrow(0, k * qn, qn),
                                        target_grads_.narrow(0, k * qn, qn));
    Rng qrng = init.Derive({"critic", k});
    critics_[k]->InitLikeTorchLinear(qrng);
  }
  target_params_.copy_(critic_params_);

  AdamOptions adam;
  adam.lr = options_.learning_rate;
  actor_adam_ = std::make_unique<Adam>(actor_->params(), actor_->grads(), adam);
  critic_adam_ = std::make_unique<Adam>(critic_params_, critic_grads_, adam);
  ent_adam_.options = adam;
  log_ent_coef_ = static_cast<float>(std::log(options_.init_ent_coef));
  dl_da_.resize(act);
}

void SacLearner::EnsureWorkspace(int64_t batch) {
  if (ws_batch_ == batch) return;
  ws_batch_ = batch;
  const int64_t obs = options_.obs_dim, act = options_.action_dim;
  eps_ = at::empty({2 * batch, act}, at::kFloat);
  sampled_action_ = at::empty({2 * batch, act}, at::kFloat);
  log_std_ = at::empty({2 * batch, act}, at::kFloat);
  log_std_pass_ = at::empty({2 * batch, act}, at::kFloat);
  logp_ = at::empty({2 * batch}, at::kFloat);
  critic_in_ = at::empty({batch, obs + act}, at::kFloat);
  critic_in_next_ = at::empty({batch, obs + act}, at::kFloat);
  critic_in_pi_ = at::empty({batch, obs + act}, at::kFloat);
  for (int k = 0; k < 2; ++k) {
    dq_[k] = at::empty({batch, 1}, at::kFloat);
    dq_pi_[k] = at::empty({batch, 1}, at::kFloat);
    d_action_[k] = at::empty({batch, act}, at::kFloat);
  }
  d_head_ = at::empty({batch, 2 * act}, at::kFloat);
}

void SacLearner::FillCriticInput(const float* obs, const float* act, int64_t batch,
                                 at::Tensor& dst) const {
  const int64_t o = options_.obs_dim, a = options_.action_dim;
  float* d = dst.data_ptr<float>();
  for (int64_t r = 0; r < batch; ++r) {
    std::memcpy(d + r * (o + a), obs + r * o, o * sizeof(float));
    std::memcpy(d + r * (o + a) + o, act + r * a, a * sizeof(float));
  }
}

int64_t SacLearner::UpdateFlops(int64_t batch) const {
  using WG = Mlp::WeightGrads;
  const int64_t a = options_.action_dim;
  int64_t f = actor_->ForwardFlops(2 * batch);                       // pi(.|s), pi(.|s')
  f += 2 * targets_[0]->ForwardFlops(batch);                         // target critics
  f += 2 * critics_[0]->ForwardFlops(batch);                         // Q(s, a)
  f += 2 * critics_[0]->BackwardFlops(batch, WG::kWrite, 0);         // critic weights
  f += 2 * critics_[0]->ForwardFlops(batch);                         // Q(s, a_pi)
  f += 2 * critics_[0]->BackwardFlops(batch, WG::kSkip, a);          // dQ/da_pi, frozen critics
  f += actor_->BackwardFlops(batch, WG::kWrite, 0);                  // actor weights
  return f;
}

void SacLearner::SyncPolicy(SacPolicy* policy) const { policy->LoadFrom(*actor_, num_updates_); }

SacPolicy SacLearner::NewPolicy() const {
  SacPolicy p(static_cast<int>(options_.obs_dim), static_cast<int>(options_.action_dim), options_.hidden,
              options_.log_std_min, options_.log_std_max);
  SyncPolicy(&p);
  return p;
}

StatusOr<SacUpdateStats> SacLearner::Update(const SacBatch& batch, Rng& rng) {
  const int64_t B = batch.batch_size();
  const int64_t O = options_.obs_dim, A = options_.action_dim;
  BTRL_CHECK_EQ(batch.obs_pair.size(0), 2 * B);
  BTRL_CHECK_EQ(batch.obs_pair.size(1), O);
  EnsureWorkspace(B);
  SacUpdateStats stats;
  const float inv_b = 1.0f / static_cast<float>(B);
  const float* obs = batch.obs_pair.data_ptr<float>();
  const float* next_obs = obs + B * O;
  const float* reward = batch.reward.data_ptr<float>();
  const float* terminal = batch.terminal.data_ptr<float>();

  // 1. pi(.|s) and pi(.|s') in one batched pass: rows [0, B) for the actor loss, [B, 2B) for the target.
  actor_->Forward(batch.obs_pair, &actor_tape_);
  const float* head = actor_tape_.output.data_ptr<float>();
  float* eps = eps_.data_ptr<float>();
  float* act_pi = sampled_action_.data_ptr<float>();
  float* ls = log_std_.data_ptr<float>();
  float* ls_pass = log_std_pass_.data_ptr<float>();
  float* logp = logp_.data_ptr<float>();
  for (int64_t i = 0; i < 2 * B * A; ++i) eps[i] = static_cast<float>(rng.Normal());
  for (int64_t r = 0; r < 2 * B; ++r) {
    const float* h = head + r * 2 * A;
    for (int64_t j = 0; j < A; ++j) {
      const float raw = h[A + j];
      ls[r * A + j] = std::clamp(raw, options_.log_std_min, options_.log_std_max);
      ls_pass[r * A + j] = (raw >= options_.log_std_min && raw <= options_.log_std_max) ? 1.0f : 0.0f;
    }
    logp[r] = SampleSquashedGaussian(h, ls + r * A, eps + r * A, static_cast<int>(A), act_pi + r * A);
  }

  // 2. Entropy coefficient: alpha for this step is the value before its own update.
  const float alpha = std::exp(log_ent_coef_);
  stats.ent_coef = alpha;
  double mean_logp_te = 0;
  for (int64_t r = 0; r < B; ++r) mean_logp_te += logp[r] + target_entropy_;
  mean_logp_te /= static_cast<double>(B);
  stats.ent_coef_loss = static_cast<float>(-log_ent_coef_ * mean_logp_te);
  ent_adam_.Step(&log_ent_coef_, static_cast<float>(-mean_logp_te));

  // 3. Soft Bellman target from the target critics.
  FillCriticInput(next_obs, act_pi + B * A, B, critic_in_next_);
  for (int k = 0; k < 2; ++k) targets_[k]->Forward(critic_in_next_, &target_tape_[k]);
  const float* qt1 = target_tape_[0].output.data_ptr<float>();
  const float* qt2 = target_tape_[1].output.data_ptr<float>();
  const float scale = static_cast<float>(options_.reward_scale);
  const float gamma = static_cast<float>(options_.gamma);
  std::vector<float>& y = target_scratch_;
  y.resize(B);
  for (int64_t r = 0; r < B; ++r) {
    y[r] = SoftBellmanTarget(reward[r], terminal[r], qt1[r], qt2[r], alpha, logp[B + r], gamma, scale);
  }

  // 4. Critic step.
  FillCriticInput(obs, batch.action.data_ptr<float>(), B, critic_in_);
  double critic_loss = 0;
  for (int k = 0; k < 2; ++k) {
    critics_[k]->Forward(critic_in_, &critic_tape_[k]);
    const float* q = critic_tape_[k].output.data_ptr<float>();
    float* dq = dq_[k].data_ptr<float>();
    double sq = 0;
    for (int64_t r = 0; r < B; ++r) {
      const float diff = q[r] - y[r];
      sq += static_cast<double>(diff) * diff;
      dq[r] = diff * inv_b;  // d/dq of 0.5 * mean(diff^2)
    }
    critic_loss += 0.5 * sq / static_cast<double>(B);
    critics_[k]->Backward(&critic_tape_[k], dq_[k], Mlp::WeightGrads::kWrite, nullptr);
  }
  stats.critic_loss = static_cast<float>(critic_loss);
  if (!std::isfinite(stats.critic_loss)) {
    return InternalError("non-finite critic loss at gradient step " + std::to_string(num_updates_ + 1));
  }
  critic_adam_->Step();

  // 5. Actor step through the updated, frozen critics.
  FillCriticInput(obs, act_pi, B, critic_in_pi_);
  for (int k = 0; k < 2; ++k) critics_[k]->Forward(critic_in_pi_, &pi_tape_[k]);
  const float* q1 = pi_tape_[0].output.data_ptr<float>();
  const float* q2 = pi_tape_[1].output.data_ptr<float>();
  float* dq1 = dq_pi_[0].data_ptr<float>();
  float* dq2 = dq_pi_[1].data_ptr<float>();
  double actor_loss = 0, mean_q = 0;
  for (int64_t r = 0; r < B; ++r) {
    const bool first = q1[r] <= q2[r];  // torch.min picks the first index on ties
    const float qmin = first ? q1[r] : q2[r];
    actor_loss += alpha * logp[r] - qmin;
    mean_q += qmin;
    dq1[r] = first ? -inv_b : 0.0f;
    dq2[r] = first ? 0.0f : -inv_b;
  }
  stats.actor_loss = static_cast<float>(actor_loss / static_cast<double>(B));
  stats.mean_q = static_cast<float>(mean_q / static_cast<double>(B));
  if (!std::isfinite(stats.actor_loss)) {
    return InternalError("non-finite actor loss at gradient step " + std::to_string(num_updates_ + 1));
  }
  for (int k = 0; k < 2; ++k) {
    critics_[k]->Backward(&pi_tape_[k], dq_pi_[k], Mlp::WeightGrads::kSkip, &d_action_[k], O, O + A);
  }
  const float* da1 = d_action_[0].data_ptr<float>();
  const float* da2 = d_action_[1].data_ptr<float>();
  float* dh = d_head_.data_ptr<float>();
  float* dl_da = dl_da_.data();
  for (int64_t r = 0; r < B; ++r) {
    for (int64_t j = 0; j < A; ++j) dl_da[j] = da1[r * A + j] + da2[r * A + j];
    float* d_mu = dh + r * 2 * A;
    float* d_ls = d_mu + A;
    SquashedGaussianBackward(ls + r * A, eps + r * A, act_pi + r * A, dl_da, alpha * inv_b,
                             static_cast<int>(A), d_mu, d_ls);
    for (int64_t j = 0; j < A; ++j) d_ls[j] *= ls_pass[r * A + j];
  }
  actor_head_tape_.ViewHeadOf(actor_tape_, B);
  actor_->Backward(&actor_head_tape_, d_head_, Mlp::WeightGrads::kWrite, nullptr);
  actor_adam_->Step();

  // 6. Targets.
  ++num_updates_;
  if (num_updates_ % options_.target_update_interval == 0) {
    kernels::Polyak(target_params_.data_ptr<float>(), critic_params_.data_ptr<float>(),
                    target_params_.numel(), static_cast<float>(options_.tau));
  }
  if (!std::isfinite(log_ent_coef_)) {
    return InternalError("non-finite entropy coefficient at gradient step " + std::to_string(num_updates_));
  }
  return stats;
}

}  // namespace btrl::rl
