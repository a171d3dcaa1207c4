#include "workers/rollout/upper_level.h"

#include <cmath>
#include <string>

#include "core/common/logging.h"

namespace btrl::rollout {

StepBasedSource::StepBasedSource(const bt::ParameterSpace& space, int context_dim, int state_dim,
                                 IndexEncoding encoding)
    : space_(space),
      context_dim_(context_dim),
      state_dim_(state_dim),
      encoding_(encoding),
      index_dim_(encoding == IndexEncoding::kOneHot ? space.size() : 1),
      obs_dim_(ObsDim(context_dim, space.size(), state_dim, encoding)),
      action_(space.max_components()) {}

void StepBasedSource::BeginEpisode(EpisodeWorld* world, Policy* policy, TransitionSink* sink) {
  BTRL_CHECK_EQ(static_cast<int>(world->context().size()), context_dim_);
  BTRL_CHECK_EQ(world->state_dim(), state_dim_);
  world_ = world;
  policy_ = policy;
  sink_ = sink;
  transitions_.clear();
}

void StepBasedSource::Observe(int an_index, std::vector<float>* obs) const {
  obs->resize(obs_dim_);
  const tasks::Context& c = world_->context();
  for (int k = 0; k < context_dim_; ++k) (*obs)[k] = static_cast<float>(c[k]);
  if (encoding_ == IndexEncoding::kOneHot) {
    for (int k = 0; k < index_dim_; ++k) (*obs)[context_dim_ + k] = k + 1 == an_index ? 1.0f : 0.0f;
  } else {
    (*obs)[context_dim_] = static_cast<float>(an_index);
  }
  world_->State(std::span<float>(obs->data() + context_dim_ + index_dim_, state_dim_));
}

Status StepBasedSource::SelectParameters(const bt::ParameterizedAction& an, std::span<double> theta) {
  BTRL_CHECK(world_ != nullptr) << "StepBasedSource used outside BeginEpisode/EndEpisode";
  if (!world_->context_known()) {
    return FailedPreconditionError("AN " + std::to_string(an.index) +
                                   " started before the world measured the episode's context");
  }
  std::vector<float> obs;
  Observe(an.index, &obs);
  const double reward = world_->TakeReward();
  if (!transitions_.empty()) {  // the previous parameterized AN's transition ends here
    Transition& prev = transitions_.back();
    prev.reward += reward;
    prev.next_obs = obs;
    prev.terminal = false;
    if (sink_ != nullptr) BTRL_RETURN_IF_ERROR(sink_->Accept(prev));
  }
  Status s = policy_->Act(obs, action_);
  if (!s.ok()) return s.WithContext("upper-level policy at AN " + std::to_string(an.index));
  Transition t;
  // Rewards earned before the first parameterized AN (pivoting's AN1, which detects the box) count
  // towards the first transition, so the transitions' rewards add up to the episode return.
  if (transitions_.empty()) t.reward = reward;
  t.obs = std::move(obs);
  t.action = action_;
  t.an_index = an.index;
  t.index = static_cast<int>(transitions_.size());
  transitions_.push_back(std::move(t));
  for (size_t j = 0; j < theta.size(); ++j) {
    const bt::ParamComponent& pc = an.components[j];
    theta[j] = Unscale(action_[j], pc.lo, pc.hi);
  }
  return Status::Ok();
}

Status StepBasedSource::EndEpisode() {
  BTRL_CHECK(world_ != nullptr);
  const double reward = world_->TakeReward();
  Status s;
  if (!transitions_.empty()) {
    Transition& last = transitions_.back();
    last.reward += reward;
    Observe(0, &last.next_obs);  // a_{t+1} = none
    last.terminal = true;
    if (sink_ != nullptr) s = sink_->Accept(last);
  }
  world_ = nullptr;
  policy_ = nullptr;
  sink_ = nullptr;
  return s;
}

void StepBasedSource::AbandonEpisode() {
  world_ = nullptr;
  policy_ = nullptr;
  sink_ = nullptr;
}

EpisodeBasedSource::EpisodeBasedSource(const bt::ParameterSpace& space, int context_dim)
    : space_(space), context_dim_(context_dim) {}

void EpisodeBasedSource::BeginEpisode(EpisodeWorld* world, Policy* policy, TransitionSink* sink) {
  world_ = world;
  policy_ = policy;
  sink_ = sink;
  transitions_.clear();
}

Status EpisodeBasedSource::SelectParameters(const bt::ParameterizedAction& an, std::span<double> theta) {
  BTRL_CHECK(world_ != nullptr) << "EpisodeBasedSource used outside BeginEpisode/EndEpisode";
  if (!world_->context_known()) {
    return FailedPreconditionError("AN " + std::to_string(an.index) +
                                   " started before the world measured the episode's context");
  }
  if (transitions_.empty()) {
    Transition t;
    const tasks::Context& c = world_->context();
    t.obs.assign(c.begin(), c.end());
    t.action.resize(space_.total_components());
    Status s = policy_->Act(t.obs, t.action);
    if (!s.ok()) return s.WithContext("episode-based upper-level policy");
    transitions_.push_back(std::move(t));
  }
  const Transition& t = transitions_.front();
  const int off = space_.offset(an.index);
  for (size_t j = 0; j < theta.size(); ++j) {
    const bt::ParamComponent& pc = an.components[j];
    theta[j] = Unscale(t.action[off + j], pc.lo, pc.hi);
  }
  return Status::Ok();
}

Status EpisodeBasedSource::EndEpisode() {
  BTRL_CHECK(world_ != nullptr);
  Status s;
  if (!transitions_.empty()) {
    Transition& t = transitions_.front();
    t.reward = world_->TakeReward();  // the whole return: nobody collected rewards meanwhile
    t.next_obs = t.obs;
    t.terminal = true;
    if (sink_ != nullptr) s = sink_->Accept(t);
  }
  world_ = nullptr;
  policy_ = nullptr;
  sink_ = nullptr;
  return s;
}

void EpisodeBasedSource::AbandonEpisode() {
  world_ = nullptr;
  policy_ = nullptr;
  sink_ = nullptr;
}

FixedThetaSource::FixedThetaSource(const bt::ParameterSpace& space, std::vector<double> theta)
    : space_(space), theta_(std::move(theta)) {
  BTRL_CHECK_EQ(static_cast<int>(theta_.size()), space_.total_components());
}

Status FixedThetaSource::SelectParameters(const bt::ParameterizedAction& an, std::span<double> theta) {
  const int off = space_.offset(an.index);
  for (size_t j = 0; j < theta.size(); ++j) theta[j] = theta_[off + j];
  return Status::Ok();
}

}  // namespace btrl::rollout
