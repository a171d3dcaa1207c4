#include "services/train/trainer.h"

namespace btrl::train {

// The training-time policy: the learner's Explore (SAC: warm-up random, then stochastic, noise from
// the episode's stream; BT-BO: the episode's context's suggestion).
class Trainer::ExplorePolicy final : public rollout::Policy {
 public:
  ExplorePolicy(Learner* l, int64_t episode, Rng rng) : l_(l), episode_(episode), rng_(rng) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    BTRL_RETURN_IF_ERROR(l_->Explore(episode_, rng_, obs, action));
    return l_->Settle();  // max_policy_lag > 0: the owed steps follow the action
  }

 private:
  Learner* l_;
  int64_t episode_;
  Rng rng_;
};

class Trainer::GreedyPolicy final : public rollout::Policy {
 public:
  explicit GreedyPolicy(Learner* l) : l_(l) {}
  Status Act(std::span<const float> obs, std::span<float> action) override {
    return l_->Greedy(obs, action);
  }

 private:
  Learner* l_;
};

class Trainer::LearnerSink final : public rollout::TransitionSink {
 public:
  LearnerSink(Learner* l, int64_t episode) : l_(l), episode_(episode) {}
  Status Accept(const rollout::Transition& t) override { return l_->Insert(episode_, t); }

 private:
  Learner* l_;
  int64_t episode_;
};

Trainer::~Trainer() = default;

StatusOr<std::unique_ptr<Trainer>> Trainer::Create(const TrainOptions& options) {
  std::unique_ptr<Trainer> t(new Trainer());
  t->options_ = options;
  BTRL_ASSIGN_OR_RETURN(t->run_, BuildRunSetup(options));
  BTRL_ASSIGN_OR_RETURN(t->learner_, NewLearner(options, t->run_));
  BTRL_ASSIGN_OR_RETURN(t->actor_,
                        t->run_.method->NewActor(*t->run_.task, {.one_hot_index = options.one_hot_index}));
  return t;
}

Status Trainer::MaybeEvaluateCurve(TrainerObserver* observer) {
  if (options_.eval_every == 0 || episodes_done_ % options_.eval_every != 0) return Status::Ok();
  if (!curve_.empty() && curve_.back().episode == episodes_done_) return Status::Ok();
  BTRL_ASSIGN_OR_RETURN(Evaluation e, Evaluate(run_.plan.training));
  CurvePoint p{episodes_done_, e.mean_return, e.collisions, e.successes};
  curve_.push_back(p);
  if (observer != nullptr) observer->OnCurvePoint(p);
  return Status::Ok();
}

Status Trainer::TrainEpisode(TrainerObserver* observer) {
  if (episodes_done_ == 0) BTRL_RETURN_IF_ERROR(MaybeEvaluateCurve(observer));
  const int64_t episode = episodes_done_;
  EpisodeRecord rec;
  rec.episode = episodes_done_;
  rec.context_index = run_.plan.ContextIndexForEpisode(episode);
  ExplorePolicy policy(learner_.get(), episode, run_.plan.ExploreStream(episode));
  LearnerSink sink(learner_.get(), episode);
  auto r = actor_->Run(run_.plan.training[rec.context_index], policy, &sink);
  if (!r.ok()) return r.status().WithContext("training episode " + std::to_string(episode));
  BTRL_RETURN_IF_ERROR(learner_->Settle());  // after the episode's last transition
  rec.episode_return = r->episode_return;
  rec.outcome = r->outcome;
  rec.steps = r->steps;
  rec.transitions = r->transitions;
  ++episodes_done_;
  rec.env_steps = learner_->env_steps();
  rec.gradient_steps = learner_->gradient_steps();
  if (observer != nullptr) observer->OnEpisode(rec);
  return MaybeEvaluateCurve(observer);
}

Status Trainer::TrainAll(TrainerObserver* observer) {
  if (episodes_done_ == 0) BTRL_RETURN_IF_ERROR(MaybeEvaluateCurve(observer));
  while (episodes_done_ < options_.episodes) BTRL_RETURN_IF_ERROR(TrainEpisode(observer));
  return Status::Ok();
}

StatusOr<Evaluation> Trainer::Evaluate(const std::vector<tasks::Context>& contexts) {
  GreedyPolicy policy(learner_.get());
  return rollout::Evaluate(*actor_, policy, contexts);
}

void Trainer::RestoreProgress(int episodes_done, std::vector<CurvePoint> curve) {
  episodes_done_ = episodes_done;
  curve_ = std::move(curve);
}

}  // namespace btrl::train
