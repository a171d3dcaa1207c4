#include "services/train/trainer.h"

#include <cmath>
#include <limits>

#include "core/rl/replay_buffer.h"
#include "core/rl/sac_learner.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/flat_obstacle2d_env.h"

namespace btrl::train {

std::string_view MethodName(Method m) {
  switch (m) {
    case Method::kBtSac: return "bt-sac";
    case Method::kBtSacEpisode: return "bt-sac-episode";
    case Method::kSac: return "sac";
  }
  return "unknown";
}

StatusOr<Method> ParseMethod(std::string_view name) {
  for (Method m : {Method::kBtSac, Method::kBtSacEpisode, Method::kSac}) {
    if (MethodName(m) == name) return m;
  }
  return InvalidArgumentError("unknown method '" + std::string(name) +
                              "' (known: bt-sac, bt-sac-episode, sac)");
}

Status TrainOptions::Validate() const {
  if (num_contexts < 1 || num_contexts > 1000) {
    return InvalidArgumentError("contexts must be in 1..1000, got " + std::to_string(num_contexts));
  }
  if (episodes < 0) return InvalidArgumentError("episodes must be >= 0");
  if (eval_every < 0) return InvalidArgumentError("eval_every must be >= 0");
  if (num_validation < 0) return InvalidArgumentError("num_validation must be >= 0");
  if (batch_size < 1) return InvalidArgumentError("batch_size must be >= 1");
  if (buffer_size < 1) return InvalidArgumentError("buffer_size must be >= 1");
  if (learning_starts < 0) return InvalidArgumentError("learning_starts must be >= 0");
  if (gradient_steps < 0) return InvalidArgumentError("gradient_steps must be >= 0");
  if (reward_scale < 0 || !std::isfinite(reward_scale)) {
    return InvalidArgumentError("reward_scale must be a positive number (0: the task's default)");
  }
  if (method == Method::kSac && task.name != "obstacle2d") {
    return InvalidArgumentError("method sac (flat, no BT) exists for task obstacle2d only");
  }
  return Status::Ok();
}

SeedPlan DeriveSeeds(int64_t seed, int num_contexts) {
  const Rng root(static_cast<uint64_t>(seed));
  return {
      .contexts = root.Derive({"contexts", num_contexts}).seed(),
      .init = root.Derive({"init"}).seed(),
      .episodes = root.Derive({"episodes"}).seed(),
      .explore = root.Derive({"explore"}).seed(),
      .replay = root.Derive({"replay"}).seed(),
      .update = root.Derive({"update"}).seed(),
  };
}

// Per-method machinery: the world, the parameter sources and the policy adapters.
class Trainer::Impl : public rollout::TransitionSink {
 public:
  explicit Impl(Trainer* t) : t_(t) {}

  // The training-time policy (warm-up random, then stochastic SAC).
  class ExplorePolicy : public rollout::Policy {
   public:
    explicit ExplorePolicy(Trainer* t) : t_(t) {}
    Status Act(std::span<const float> obs, std::span<float> action) override {
      return t_->ExploreAction(obs, action);
    }

   private:
    Trainer* t_;
  };
  class GreedyPolicy : public rollout::Policy {
   public:
    explicit GreedyPolicy(rl::SacLearner* l) : l_(l) {}
    Status Act(std::span<const float> obs, std::span<float> action) override {
      return l_->Act(obs, /*deterministic=*/true, nullptr, action);
    }

   private:
    rl::SacLearner* l_;
  };

  Status Accept(const rollout::Transition& tr) override {
    return t_->AddTransition(tr.obs, tr.action, tr.reward, tr.next_obs, tr.terminal);
  }

  Trainer* t_;
  std::unique_ptr<rollout::EpisodeWorld> world;  // BT methods
  std::unique_ptr<rollout::StepBasedSource> step_source;
  std::unique_ptr<rollout::EpisodeBasedSource> episode_source;
  sim::FlatObstacle2dEnv flat_env;  // flat SAC
  std::unique_ptr<ExplorePolicy> explore;
  std::unique_ptr<GreedyPolicy> greedy;
  rl::SacBatch batch;
};

Trainer::~Trainer() = default;

StatusOr<std::unique_ptr<Trainer>> Trainer::Create(const TrainOptions& options) {
  BTRL_RETURN_IF_ERROR(options.Validate());
  std::unique_ptr<Trainer> t(new Trainer());
  t->options_ = options;
  BTRL_ASSIGN_OR_RETURN(t->task_, sim::MakeTask(options.task));
  const tasks::ContextSpace& space = t->task_->context_space();
  t->seeds_ = DeriveSeeds(options.seed, options.num_contexts);
  Rng contexts_rng(t->seeds_.contexts);
  t->train_contexts_ = space.LatinHypercube(options.num_contexts, contexts_rng);
  Rng validation_rng = Rng(options.validation_seed).Derive({"validation", options.num_validation});
  t->validation_contexts_ = space.LatinHypercube(options.num_validation, validation_rng);

  t->impl_ = std::make_unique<Impl>(t.get());
  Impl& impl = *t->impl_;
  const bt::ParameterSpace& params = t->task_->tree().parameter_space();
  switch (options.method) {
    case Method::kBtSac:
      impl.world = t->task_->NewWorld();
      impl.step_source = std::make_unique<rollout::StepBasedSource>(
          params, space.size(), impl.world->state_dim(),
          options.one_hot_index ? rollout::IndexEncoding::kOneHot : rollout::IndexEncoding::kScalar);
      t->obs_dim_ = impl.step_source->obs_dim();
      t->action_dim_ = impl.step_source->action_dim();
      break;
    case Method::kBtSacEpisode:
      impl.world = t->task_->NewWorld();
      impl.episode_source = std::make_unique<rollout::EpisodeBasedSource>(params, space.size());
      t->obs_dim_ = impl.episode_source->obs_dim();
      t->action_dim_ = impl.episode_source->action_dim();
      break;
    case Method::kSac:
      t->obs_dim_ = sim::FlatObstacle2dEnv::kObsDim;
      t->action_dim_ = sim::FlatObstacle2dEnv::kActionDim;
      break;
  }
  rl::SacOptions sac;
  sac.obs_dim = t->obs_dim_;
  sac.action_dim = t->action_dim_;
  sac.hidden = options.hidden;
  sac.learning_rate = options.learning_rate;
  sac.tau = options.tau;
  sac.gamma = options.gamma;
  sac.reward_scale = options.reward_scale > 0 ? options.reward_scale : t->task_->reward_scale();
  BTRL_RETURN_IF_ERROR(sac.Validate());
  t->learner_ = std::make_unique<rl::SacLearner>(sac, t->seeds_.init);
  t->replay_ = std::make_unique<rl::ReplayBuffer>(t->obs_dim_, t->action_dim_, options.buffer_size);
  t->episode_rng_ = Rng(t->seeds_.episodes);
  t->explore_rng_ = Rng(t->seeds_.explore);
  t->replay_rng_ = Rng(t->seeds_.replay);
  t->update_rng_ = Rng(t->seeds_.update);
  impl.explore = std::make_unique<Impl::ExplorePolicy>(t.get());
  impl.greedy = std::make_unique<Impl::GreedyPolicy>(t->learner_.get());
  return t;
}

Status Trainer::ExploreAction(std::span<const float> obs, std::span<float> action) {
  if (env_steps_ < options_.learning_starts) {
    for (float& a : action) a = static_cast<float>(explore_rng_.Uniform(-1.0, 1.0));
    return Status::Ok();
  }
  return learner_->Act(obs, /*deterministic=*/false, &explore_rng_, action);
}

Status Trainer::AddTransition(std::span<const float> obs, std::span<const float> action,
                              double reward, std::span<const float> next_obs, bool terminal) {
  Status s = replay_->Add(obs, action, static_cast<float>(reward), next_obs, terminal);
  if (!s.ok()) {
    return s.WithContext("episode " + std::to_string(episodes_done_) + ", transition " +
                         std::to_string(env_steps_ + 1));
  }
  ++env_steps_;
  if (env_steps_ <= options_.learning_starts) return Status::Ok();
  for (int g = 0; g < options_.gradient_steps; ++g) {
    replay_->Sample(options_.batch_size, replay_rng_, &impl_->batch);
    auto stats = learner_->Update(impl_->batch, update_rng_);
    if (!stats.ok()) {
      return stats.status().WithContext("training stopped in episode " +
                                        std::to_string(episodes_done_) + " at transition " +
                                        std::to_string(env_steps_));
    }
  }
  return Status::Ok();
}

StatusOr<ContextResult> Trainer::RunEpisodeIn(const tasks::Context& c, bool deterministic,
                                              int* transitions) {
  Impl& impl = *impl_;
  ContextResult r;
  r.context = c;
  *transitions = 0;
  rollout::Policy* policy = deterministic ? static_cast<rollout::Policy*>(impl.greedy.get())
                                          : static_cast<rollout::Policy*>(impl.explore.get());
  if (options_.method == Method::kSac) {
    sim::FlatObstacle2dEnv& env = impl.flat_env;
    BTRL_RETURN_IF_ERROR(env.Reset(c));
    float obs[sim::FlatObstacle2dEnv::kObsDim], next[sim::FlatObstacle2dEnv::kObsDim];
    float action[sim::FlatObstacle2dEnv::kActionDim];
    env.Observe(obs);
    double ret = 0;
    for (;;) {
      BTRL_RETURN_IF_ERROR(policy->Act(obs, action));
      const sim::FlatStep step = env.Step(action);
      ret += step.reward;
      env.Observe(next);
      if (!deterministic) {
        BTRL_RETURN_IF_ERROR(AddTransition(obs, action, step.reward, next, step.terminal));
        ++*transitions;
      }
      if (step.done()) break;
      std::copy(std::begin(next), std::end(next), std::begin(obs));
    }
    r.episode_return = ret;
    r.outcome = env.outcome();
    r.steps = env.world().steps();
    return r;
  }
  rollout::EpisodeWorld& world = *impl.world;
  BTRL_RETURN_IF_ERROR(world.Reset(c));
  rollout::TransitionSink* sink = deterministic ? nullptr : &impl;
  bt::ParameterSource* source;
  if (impl.step_source) {
    impl.step_source->BeginEpisode(&world, policy, sink);
    source = impl.step_source.get();
  } else {
    impl.episode_source->BeginEpisode(&world, policy, sink);
    source = impl.episode_source.get();
  }
  BTRL_ASSIGN_OR_RETURN(auto instance, task_->tree().Instantiate(
                                           {.host = &world, .params = source, .clock = &world.clock()}));
  auto summary = rollout::RunEpisode(*instance, world);
  Status end = impl.step_source ? impl.step_source->EndEpisode() : impl.episode_source->EndEpisode();
  if (!summary.ok()) return summary.status();
  BTRL_RETURN_IF_ERROR(end);
  *transitions = static_cast<int>(impl.step_source ? impl.step_source->transitions().size()
                                                   : impl.episode_source->transitions().size());
  r.outcome = summary->outcome;
  r.steps = summary->steps;
  r.episode_return = world.episode_return();
  return r;
}

Status Trainer::MaybeEvaluateCurve(TrainerObserver* observer) {
  if (options_.eval_every == 0 || episodes_done_ % options_.eval_every != 0) return Status::Ok();
  if (!curve_.empty() && curve_.back().episode == episodes_done_) return Status::Ok();
  BTRL_ASSIGN_OR_RETURN(Evaluation e, Evaluate(train_contexts_));
  CurvePoint p{episodes_done_, e.mean_return, e.collisions, e.successes};
  curve_.push_back(p);
  if (observer != nullptr) observer->OnCurvePoint(p);
  return Status::Ok();
}

Status Trainer::TrainEpisode(TrainerObserver* observer) {
  if (episodes_done_ == 0) BTRL_RETURN_IF_ERROR(MaybeEvaluateCurve(observer));
  EpisodeRecord rec;
  rec.episode = episodes_done_;
  rec.context_index = static_cast<int>(episode_rng_.UniformInt(train_contexts_.size()));
  int transitions = 0;
  auto r = RunEpisodeIn(train_contexts_[rec.context_index], /*deterministic=*/false, &transitions);
  if (!r.ok()) return r.status().WithContext("training episode " + std::to_string(episodes_done_));
  rec.episode_return = r->episode_return;
  rec.outcome = r->outcome;
  rec.steps = r->steps;
  rec.transitions = transitions;
  ++episodes_done_;
  rec.env_steps = env_steps_;
  rec.gradient_steps = learner_->num_updates();
  if (observer != nullptr) observer->OnEpisode(rec);
  return MaybeEvaluateCurve(observer);
}

Status Trainer::TrainAll(TrainerObserver* observer) {
  if (episodes_done_ == 0) BTRL_RETURN_IF_ERROR(MaybeEvaluateCurve(observer));
  while (episodes_done_ < options_.episodes) BTRL_RETURN_IF_ERROR(TrainEpisode(observer));
  return Status::Ok();
}

StatusOr<Evaluation> Trainer::Evaluate(const std::vector<tasks::Context>& contexts) {
  Evaluation e;
  for (size_t i = 0; i < contexts.size(); ++i) {
    int transitions = 0;
    auto r = RunEpisodeIn(contexts[i], /*deterministic=*/true, &transitions);
    if (!r.ok()) return r.status().WithContext("evaluation on context " + std::to_string(i));
    r->index = static_cast<int>(i);
    e.mean_return += r->episode_return;
    e.collisions += r->outcome == tasks::Outcome::kCollision;
    e.successes += r->outcome == tasks::Outcome::kSuccess;
    e.contexts.push_back(std::move(*r));
  }
  if (!contexts.empty()) e.mean_return /= static_cast<double>(contexts.size());
  return e;
}

void Trainer::RestoreProgress(int episodes_done, int64_t env_steps, std::vector<CurvePoint> curve) {
  episodes_done_ = episodes_done;
  env_steps_ = env_steps;
  curve_ = std::move(curve);
}

}  // namespace btrl::train
