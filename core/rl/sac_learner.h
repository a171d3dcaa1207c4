// SacLearner: Soft Actor-Critic (Haarnoja et al. 2018) with Stable-Baselines3's semantics and
// defaults (SAC, MlpPolicy): a tanh-squashed Gaussian actor, two Q critics with Polyak-averaged
// targets, automatic entropy tuning, Adam for all three, one gradient step per Update().
//
// Update order is SB3's: sample pi(.|s) for the batch; step log alpha on
// -(log alpha * (log pi + target_entropy)).mean() using alpha before the step; build the target
// y = scale * r + (1 - terminal) * gamma * (min_k Q'_k(s', a') - alpha log pi(a'|s')); step both
// critics on 0.5 * sum_k MSE(Q_k(s, a), y); step the actor on mean(alpha log pi - min_k Q_k(s, a_pi))
// with the *updated* critics, whose weights stay frozen for that backward pass; Polyak-update targets.
//
// Gradients are computed by explicit backward passes over flat-parameter networks (see mlp.h); the
// autograd formulation in sac_autograd.h is the reference the tests hold this one to.
//
// Thread safety: none. One learner, one thread (call torch::set_num_threads(1) in the process).
#pragma once

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <span>
#include <vector>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/rl/adam.h"
#include "core/rl/mlp.h"
#include "core/rl/replay_buffer.h"
#include "core/rl/sac_policy.h"

namespace btrl::rl {

struct SacOptions {
  int obs_dim = 0;                         // required
  int action_dim = 0;                      // required; actions live in [-1, 1]^action_dim
  std::vector<int64_t> hidden = {256, 256};  // MLP widths of actor and critics (ReLU)
  double learning_rate = 3e-4;             // actor, critics and entropy coefficient
  double tau = 0.005;                      // Polyak coefficient of the target critics
  double gamma = 0.99;                     // discount
  double reward_scale = 1.0;               // rewards are multiplied by this before learning
  double init_ent_coef = 1.0;              // alpha at start (log alpha = log of this)
  double target_entropy = std::numeric_limits<double>::quiet_NaN();  // NaN: -action_dim
  float log_std_min = -20.0f;              // clamp of the actor's log standard deviation
  float log_std_max = 2.0f;
  int target_update_interval = 1;          // gradient steps between Polyak updates

  Status Validate() const;
};

// The soft Bellman target of one transition:
//   y = scale * r + (1 - terminal) * gamma * (min(q1', q2') - alpha * log pi(a'|s')).
// A terminal transition (the episode ended there) does not bootstrap; a time-limit truncation is
// not terminal and does.
inline float SoftBellmanTarget(float reward, float terminal, float q1_next, float q2_next,
                               float alpha, float logp_next, float gamma, float reward_scale) {
  const float next_v = std::min(q1_next, q2_next) - alpha * logp_next;
  return reward * reward_scale + (1.0f - terminal) * gamma * next_v;
}

struct SacUpdateStats {
  float critic_loss = 0;
  float actor_loss = 0;
  float ent_coef = 0;       // alpha used in this step (before its own update)
  float ent_coef_loss = 0;
  float mean_q = 0;         // mean of min_k Q_k(s, a_pi)
};

class SacLearner {
 public:
  // Networks are initialised as PyTorch's nn.Linear would be, from streams derived from init_seed.
  SacLearner(const SacOptions& options, uint64_t init_seed);

  const SacOptions& options() const { return options_; }

  // Acting lives in SacPolicy: a policy of this learner's actor shape holding its current weights
  // (version = num_updates()). SyncPolicy copies the current actor weights into *policy.
  SacPolicy NewPolicy() const;
  void SyncPolicy(SacPolicy* policy) const;

  // One gradient step on the batch; the actor's noise comes from rng. A non-finite loss or
  // parameter stops with an error naming the gradient step; the networks are then unusable.
  StatusOr<SacUpdateStats> Update(const SacBatch& batch, Rng& rng);

  int64_t num_updates() const { return num_updates_; }

  // Matrix-product FLOPs of one Update at this batch size: the work no implementation of these
  // semantics can skip (gradients nobody reads excluded). Divided into a machine's GEMM rate it
  // gives the update-rate ceiling `btrl bench` reports.
  int64_t UpdateFlops(int64_t batch) const;
  float ent_coef() const { return std::exp(log_ent_coef_); }

  // State, for checkpoints and tests. The critic pair and its targets each live in one flat tensor
  // (critic 1's parameters, then critic 2's).
  Mlp& actor() { return *actor_; }
  Mlp& critic(int k) { return *critics_[k]; }
  Mlp& critic_target(int k) { return *targets_[k]; }
  at::Tensor& critic_params() { return critic_params_; }
  at::Tensor& target_params() { return target_params_; }
  Adam& actor_optimizer() { return *actor_adam_; }
  Adam& critic_optimizer() { return *critic_adam_; }
  ScalarAdam& ent_coef_optimizer() { return ent_adam_; }
  float& log_ent_coef() { return log_ent_coef_; }
  void set_num_updates(int64_t n) { num_updates_ = n; }

 private:
  void EnsureWorkspace(int64_t batch);
  // Writes [obs rows | action rows] into dst [B, obs_dim + action_dim].
  void FillCriticInput(const float* obs, const float* act, int64_t batch, at::Tensor& dst) const;

  SacOptions options_;
  float target_entropy_;
  std::unique_ptr<Mlp> actor_;
  at::Tensor critic_params_, critic_grads_, target_params_, target_grads_;
  std::unique_ptr<Mlp> critics_[2];
  std::unique_ptr<Mlp> targets_[2];
  std::unique_ptr<Adam> actor_adam_, critic_adam_;
  ScalarAdam ent_adam_;
  float log_ent_coef_ = 0.0f;
  int64_t num_updates_ = 0;

  // Reused per-update buffers (sized for the last batch size).
  int64_t ws_batch_ = -1;
  MlpTape actor_tape_, actor_head_tape_;
  MlpTape critic_tape_[2], target_tape_[2], pi_tape_[2];
  at::Tensor eps_, sampled_action_, log_std_, log_std_pass_, logp_;
  at::Tensor critic_in_, critic_in_next_, critic_in_pi_;
  at::Tensor dq_[2], dq_pi_[2], d_action_[2], d_head_;
  std::vector<float> target_scratch_, dl_da_;
};

}  // namespace btrl::rl
