// SacPolicy: inference with a SAC actor (a tanh-squashed Gaussian), apart from the learner: it owns
// a copy of the actor's weights at one version and its own buffers, and never changes them except
// through Load. The learner's actors, the evaluator and a worker acting locally all act through
// this class, so the same weights give bit-identical actions wherever they run.
//
// Thread safety: Act is const but uses the policy's scratch buffers; one thread per SacPolicy.
#pragma once

#include <ATen/ATen.h>

#include <memory>
#include <span>
#include <vector>

#include "core/common/random.h"
#include "core/common/status.h"
#include "core/rl/mlp.h"
#include "core/rl/policy_snapshot.h"

namespace btrl::rl {

class SacPolicy {
 public:
  // An actor of this shape with all-zero weights (version -1) until Load.
  SacPolicy(int obs_dim, int action_dim, std::vector<int64_t> hidden, float log_std_min = -20.0f,
            float log_std_max = 2.0f);

  int obs_dim() const { return obs_dim_; }
  int action_dim() const { return action_dim_; }
  int64_t version() const { return version_; }

  // Copies the snapshot's weights in. A snapshot of another shape (dimensions, widths, parameter
  // count) is refused and leaves the policy unchanged.
  Status Load(const PolicySnapshot& snapshot);
  // Copies `actor` (an Mlp of this policy's shape) in and sets the version; for the learner's own
  // policy, which is refreshed without building a snapshot.
  void LoadFrom(const Mlp& actor, int64_t version);
  PolicySnapshot Snapshot() const;

  // One action in [-1, 1]^action_dim for one observation. Deterministic: tanh(mean); otherwise a
  // reparameterised sample with noise from *rng (action_dim normal draws). A wrongly sized input or
  // a non-finite network output is an error and leaves `action` untouched.
  Status Act(std::span<const float> obs, bool deterministic, Rng* rng, std::span<float> action) const;

 private:
  int obs_dim_, action_dim_;
  std::vector<int64_t> hidden_;
  float log_std_min_, log_std_max_;
  Mlp actor_;
  int64_t version_ = -1;
  mutable at::Tensor obs_;
  mutable MlpTape tape_;
  mutable std::vector<float> log_std_, eps_;
};

}  // namespace btrl::rl
