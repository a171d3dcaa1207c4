#include "core/rl/sac_policy.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "core/rl/squashed_gaussian.h"

namespace btrl::rl {
namespace {

std::vector<int64_t> ActorSizes(int obs_dim, const std::vector<int64_t>& hidden, int action_dim) {
  std::vector<int64_t> s{obs_dim};
  s.insert(s.end(), hidden.begin(), hidden.end());
  s.push_back(2 * action_dim);
  return s;
}

}  // namespace

SacPolicy::SacPolicy(int obs_dim, int action_dim, std::vector<int64_t> hidden, float log_std_min,
                     float log_std_max)
    : obs_dim_(obs_dim),
      action_dim_(action_dim),
      hidden_(std::move(hidden)),
      log_std_min_(log_std_min),
      log_std_max_(log_std_max),
      actor_(ActorSizes(obs_dim, hidden_, action_dim)),
      obs_(at::empty({1, obs_dim}, at::kFloat)),
      log_std_(action_dim),
      eps_(action_dim) {
  actor_.params().zero_();
}

Status SacPolicy::Load(const PolicySnapshot& s) {
  if (s.obs_dim != obs_dim_ || s.action_dim != action_dim_ || s.hidden != hidden_) {
    return InvalidArgumentError("policy snapshot v" + std::to_string(s.version) + " has shape obs " +
                                std::to_string(s.obs_dim) + " / action " + std::to_string(s.action_dim) +
                                ", this policy obs " + std::to_string(obs_dim_) + " / action " +
                                std::to_string(action_dim_) + " (or other hidden widths)");
  }
  if (static_cast<int64_t>(s.actor.size()) != actor_.num_params()) {
    return InvalidArgumentError("policy snapshot v" + std::to_string(s.version) + " has " +
                                std::to_string(s.actor.size()) + " actor parameters, expected " +
                                std::to_string(actor_.num_params()));
  }
  for (float v : s.actor) {
    if (!std::isfinite(v)) {
      return InvalidArgumentError("policy snapshot v" + std::to_string(s.version) +
                                  " has a non-finite weight");
    }
  }
  std::memcpy(actor_.params().data_ptr<float>(), s.actor.data(), s.actor.size() * sizeof(float));
  log_std_min_ = s.log_std_min;
  log_std_max_ = s.log_std_max;
  version_ = s.version;
  return Status::Ok();
}

void SacPolicy::LoadFrom(const Mlp& actor, int64_t version) {
  actor_.params().copy_(actor.params());
  version_ = version;
}

PolicySnapshot SacPolicy::Snapshot() const {
  PolicySnapshot s;
  s.version = version_;
  s.obs_dim = obs_dim_;
  s.action_dim = action_dim_;
  s.hidden = hidden_;
  s.log_std_min = log_std_min_;
  s.log_std_max = log_std_max_;
  const float* p = actor_.params().data_ptr<float>();
  s.actor.assign(p, p + actor_.num_params());
  return s;
}

Status SacPolicy::Act(std::span<const float> obs, bool deterministic, Rng* rng,
                      std::span<float> action) const {
  const int a = action_dim_;
  if (static_cast<int>(obs.size()) != obs_dim_ || static_cast<int>(action.size()) != a) {
    return InvalidArgumentError("SacPolicy::Act: observation has " + std::to_string(obs.size()) +
                                " values and action " + std::to_string(action.size()) +
                                ", the policy takes " + std::to_string(obs_dim_) + " and gives " +
                                std::to_string(a));
  }
  std::memcpy(obs_.data_ptr<float>(), obs.data(), obs.size() * sizeof(float));
  actor_.Forward(obs_, &tape_);
  const float* head = tape_.output.data_ptr<float>();
  for (int j = 0; j < 2 * a; ++j) {
    if (!std::isfinite(head[j])) {
      return InternalError("the actor (policy v" + std::to_string(version_) +
                           ") produced a non-finite output");
    }
  }
  if (deterministic) {
    for (int j = 0; j < a; ++j) action[j] = std::tanh(head[j]);
    return Status::Ok();
  }
  if (rng == nullptr) return InvalidArgumentError("SacPolicy::Act: a stochastic action needs an Rng");
  for (int j = 0; j < a; ++j) {
    log_std_[j] = std::clamp(head[a + j], log_std_min_, log_std_max_);
    eps_[j] = static_cast<float>(rng->Normal());
  }
  SampleSquashedGaussian(head, log_std_.data(), eps_.data(), a, action.data());
  return Status::Ok();
}

}  // namespace btrl::rl
