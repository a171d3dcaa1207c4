#include "services/learner/run_server.h"

#include <cmath>
#include <string>

namespace btrl::learner {

StatusOr<std::unique_ptr<RunServer>> RunServer::Create(const train::TrainOptions& options,
                                                       int checkpoint_every) {
  if (checkpoint_every < 1) return InvalidArgumentError("checkpoint_every must be >= 1");
  std::unique_ptr<RunServer> s(new RunServer());
  s->options_ = options;
  s->checkpoint_every_ = checkpoint_every;
  BTRL_ASSIGN_OR_RETURN(s->setup_, train::BuildRunSetup(options));
  BTRL_ASSIGN_OR_RETURN(s->learner_, train::NewLearner(options, s->setup_));
  s->Freeze(0);
  return s;
}

Status RunServer::Restore(const checkpoint::LearnerState& state, std::string_view replay_rows,
                          int64_t episodes_done) {
  if (episodes_done < 0 || episodes_done > options_.episodes) {
    return InvalidArgumentError("cannot resume at episode " + std::to_string(episodes_done) + " of " +
                                std::to_string(options_.episodes));
  }
  BTRL_RETURN_IF_ERROR(learner_->Restore(state, replay_rows));
  episodes_done_ = episodes_done;
  replay_checkpointed_ = learner_->table().buffer().total_added();
  snapshots_.clear();
  Freeze(episodes_done);
  return Status::Ok();
}

bool RunServer::IsEvalVersion(int64_t v) const {
  if (v == options_.episodes || v == 0) return true;
  return options_.eval_every > 0 && v % options_.eval_every == 0;
}

void RunServer::Freeze(int64_t version) {
  auto p = learner_->Freeze(version);
  if (!p.ok()) return;  // a learner's own weights always load; a non-finite net fails on Act instead
  snapshots_[version] = std::move(*p);
  while (snapshots_.size() > static_cast<size_t>(kKeptSnapshots)) snapshots_.erase(snapshots_.begin());
  weights_ = learner_->Weights(version);
}

ActionReply RunServer::Reject(uint64_t* counter, std::string message) {
  if (counter != nullptr) ++*counter;
  ActionReply r;
  r.code = ReplyCode::kRejected;
  r.message = std::move(message);
  r.env_steps = env_steps();
  r.gradient_steps = gradient_steps();
  return r;
}

void RunServer::Settle() {
  if (!failed_.ok()) return;
  failed_ = learner_->Settle();
}

std::optional<ActionReply> RunServer::Handle(const ActionRequest& r) {
  if (!failed_.ok()) return Reject(nullptr, "the run failed: " + failed_.message());
  for (float v : r.obs) {
    if (!std::isfinite(v)) return Reject(&counters_.malformed, "the observation has a non-finite value");
  }
  if (!r.end && static_cast<int>(r.obs.size()) != setup_.obs_dim) {
    return Reject(&counters_.malformed, "the observation has " + std::to_string(r.obs.size()) +
                                            " values, the run's policy takes " + std::to_string(setup_.obs_dim));
  }
  if (r.mode == EpisodeMode::kTrain) return HandleTrain(r);
  return HandleEval(r);
}

Status RunServer::InsertChecked(EpisodeCache& ep, const rollout::Transition& t) {
  if (t.index < 0 || t.index >= static_cast<int>(ep.actions.size())) {
    return InvalidArgumentError("transition index " + std::to_string(t.index) + " was never served (" +
                                std::to_string(ep.actions.size()) + " actions so far)");
  }
  if (t.obs != ep.obs[t.index] || t.action != ep.actions[t.index]) {
    return InvalidArgumentError("transition " + std::to_string(t.index) +
                                " does not match the observation and action served at that step");
  }
  Status s = learner_->Insert(ep.episode, t);
  if (s.code() == StatusCode::kAlreadyExists) {
    ++counters_.duplicates;
    ++ep.inserted;
    return Status::Ok();
  }
  if (s.ok()) {
    ++counters_.inserted;
    ++ep.inserted;
  }
  return s;
}

std::optional<ActionReply> RunServer::HandleTrain(const ActionRequest& r) {
  if (r.episode < 0 || r.episode >= options_.episodes) {
    return Reject(&counters_.future, "training episode " + std::to_string(r.episode) +
                                         " is outside the run's budget of " + std::to_string(options_.episodes));
  }
  if (r.episode > episodes_done_) return std::nullopt;  // lag 0: its predecessor is still running
  const bool cached = r.episode == current_.episode || (r.episode == previous_.episode && previous_.ended);
  if (r.episode < episodes_done_ && !cached) {
    return Reject(&counters_.stale, "training episode " + std::to_string(r.episode) + " is already done");
  }
  if (!cached) {  // r.episode == episodes_done_: a new episode starts
    previous_ = std::move(current_);
    current_ = EpisodeCache{.episode = r.episode, .rng = setup_.plan.ExploreStream(r.episode)};
  }
  if (cached && r.episode == current_.episode && !current_.ended && r.step == 0 && !r.end &&
      !r.transition.has_value() && current_.inserted == 0 && !current_.obs.empty() && r.obs != current_.obs[0]) {
    // A hardware re-run of an aborted episode (see the header): nothing of the first attempt is in.
    current_ = EpisodeCache{.episode = r.episode, .rng = setup_.plan.ExploreStream(r.episode)};
  }
  EpisodeCache& ep = r.episode == current_.episode ? current_ : previous_;
  if (r.transition.has_value()) {
    if (!r.end && r.transition->next_obs != r.obs) {
      return Reject(&counters_.malformed, "transition " + std::to_string(r.transition->index) +
                                              "'s next observation is not the observation acted on");
    }
    if (Status s = InsertChecked(ep, *r.transition); !s.ok()) {
      return Reject(s.code() == StatusCode::kInvalidArgument ? &counters_.malformed : nullptr, s.message());
    }
  }
  ActionReply reply;
  if (r.end) {
    if (!ep.ended) {
      if (Status s = learner_->Settle(); !s.ok()) {  // the episode's owed steps, before it counts
        failed_ = s;
        return Reject(nullptr, "the run failed: " + s.message());
      }
      ep.ended = true;
      ++episodes_done_;
      ep.end_env_steps = env_steps();
      ep.end_gradient_steps = gradient_steps();
      AfterEpisode();
    }
    reply.env_steps = ep.end_env_steps;
    reply.gradient_steps = ep.end_gradient_steps;
    return reply;
  }
  if (ep.ended && r.step >= static_cast<int>(ep.actions.size())) {
    return Reject(&counters_.stale, "training episode " + std::to_string(r.episode) + " already ended");
  }
  if (r.step < static_cast<int>(ep.actions.size())) {  // a re-run of a lost episode
    if (r.obs != ep.obs[r.step]) {
      return Reject(&counters_.malformed, "step " + std::to_string(r.step) + " of episode " +
                                              std::to_string(r.episode) + " was served for another observation");
    }
    reply.action = ep.actions[r.step];
  } else if (r.step == static_cast<int>(ep.actions.size())) {
    reply.action.resize(setup_.action_dim);
    Status s = learner_->Explore(ep.episode, ep.rng, r.obs, reply.action);
    if (!s.ok()) return Reject(nullptr, s.message());
    ep.obs.push_back(r.obs);
    ep.actions.push_back(reply.action);
  } else {
    return Reject(&counters_.malformed, "step " + std::to_string(r.step) + " skips step " +
                                            std::to_string(ep.actions.size()));
  }
  reply.env_steps = env_steps();
  reply.gradient_steps = gradient_steps();
  return reply;
}

std::optional<ActionReply> RunServer::HandleEval(const ActionRequest& r) {
  const int64_t v = r.eval_version;
  if (v < 0 || v > options_.episodes) {
    return Reject(&counters_.future, "policy version " + std::to_string(v) + " is outside 0.." +
                                         std::to_string(options_.episodes));
  }
  if (!IsEvalVersion(v)) {
    return Reject(&counters_.future, "policy version " + std::to_string(v) + " is not an evaluation point");
  }
  auto it = snapshots_.find(v);
  if (it == snapshots_.end()) {
    if (v > episodes_done_) return std::nullopt;
    return Reject(&counters_.stale, "policy version " + std::to_string(v) + " is no longer kept");
  }
  ActionReply reply;
  reply.action.resize(setup_.action_dim);
  Status s = it->second->Act(r.obs, reply.action);
  if (!s.ok()) return Reject(nullptr, s.message());
  reply.env_steps = env_steps();
  reply.gradient_steps = gradient_steps();
  return reply;
}

void RunServer::AfterEpisode() {
  const int64_t v = episodes_done_;
  if (IsEvalVersion(v)) Freeze(v);
  if (v % checkpoint_every_ == 0 || v == options_.episodes) {
    CheckpointOut c;
    c.episodes_done = v;
    c.learner_state = learner_->Capture().SerializeAsString();
    const rl::ReplayBuffer& rb = learner_->table().buffer();  // BT-BO: its evaluations
    c.replay_total_rows = rb.total_added();
    c.replay_first_row = std::max(replay_checkpointed_, rb.total_added() - rb.capacity());
    c.replay_rows = learner_->ReplayRows(c.replay_first_row, c.replay_total_rows);
    replay_checkpointed_ = rb.total_added();
    checkpoint_ = std::move(c);
  }
}

std::optional<CheckpointOut> RunServer::TakeCheckpoint() {
  auto c = std::move(checkpoint_);
  checkpoint_.reset();
  return c;
}

std::optional<rl::PolicySnapshot> RunServer::TakeWeights() {
  auto w = std::move(weights_);
  weights_.reset();
  return w;
}

}  // namespace btrl::learner
