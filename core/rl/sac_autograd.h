// AutogradSac: the same SAC update written the straightforward way, with LibTorch modules,
// autograd and torch::optim::Adam, line for line as Stable-Baselines3's SAC.train(). It is the
// reference SacLearner is tested against (same initial weights, same noise: equal parameters after
// several steps) and the baseline `btrl bench` measures the explicit-gradient learner against.
//
// Thread safety: none.
#pragma once

#include <memory>

#include "core/common/random.h"
#include "core/rl/replay_buffer.h"
#include "core/rl/sac_learner.h"

namespace btrl::rl {

struct AutogradSacOptions {
  // Exclude the critics' weights from the actor loss's backward pass (requires_grad off while
  // back-propagating to the actions). SB3 computes and discards those gradients.
  bool freeze_critics_for_actor = false;
};

class AutogradSac {
 public:
  // Copies the initial weights of `init` (so both start identical).
  AutogradSac(SacLearner& init, AutogradSacOptions options);
  ~AutogradSac();

  // One SB3 gradient step; draws the actor noise from rng in the same order as SacLearner.
  SacUpdateStats Update(const SacBatch& batch, Rng& rng);

  // Flat parameters in SacLearner's layout, for comparison.
  at::Tensor ActorParams() const;
  at::Tensor CriticParams() const;
  at::Tensor TargetParams() const;
  float log_ent_coef() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace btrl::rl
