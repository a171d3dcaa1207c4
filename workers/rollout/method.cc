#include "workers/rollout/method.h"

#include <algorithm>

#include "workers/rollout/episode_runner.h"

namespace btrl::rollout {
namespace {

Status NeedsParameters(const Task& task, std::string_view method) {
  if (task.tree().parameter_space().total_components() == 0) {
    return InvalidArgumentError(std::string(method) + " learns the tree's parameters, but " +
                                task.tree_source() + " has no learnable port");
  }
  return Status::Ok();
}

// Runs the tree with a ParameterSource of type Source (step- or episode-based).
template <typename Source>
class BtActor final : public EpisodeActor {
 public:
  BtActor(const Task& task, std::unique_ptr<EpisodeWorld> world, std::unique_ptr<Source> source)
      : task_(task), world_(std::move(world)), source_(std::move(source)) {}

  int obs_dim() const override { return source_->obs_dim(); }
  int action_dim() const override { return source_->action_dim(); }

  StatusOr<EpisodeResult> Run(const tasks::Context& c, Policy& policy, TransitionSink* sink,
                              const std::atomic<bool>* stop) override {
    BTRL_RETURN_IF_ERROR(world_->Reset(c));
    source_->BeginEpisode(world_.get(), &policy, sink);
    auto instance = task_.tree().Instantiate(
        {.host = world_.get(), .params = source_.get(), .clock = &world_->clock()});
    if (!instance.ok()) {
      (void)source_->EndEpisode();
      return instance.status();
    }
    auto summary = RunEpisode(**instance, *world_, {.stop = stop});
    if (!summary.ok()) {
      source_->AbandonEpisode();
      return summary.status();
    }
    BTRL_RETURN_IF_ERROR(source_->EndEpisode());
    EpisodeResult r;
    r.outcome = summary->outcome;
    r.steps = summary->steps;
    r.reason = summary->reason;
    r.episode_return = world_->episode_return();
    r.transitions = static_cast<int>(source_->transitions().size());
    return r;
  }

 private:
  const Task& task_;
  std::unique_ptr<EpisodeWorld> world_;
  std::unique_ptr<Source> source_;
};

class FlatActor final : public EpisodeActor {
 public:
  explicit FlatActor(std::unique_ptr<FlatEnv> env)
      : env_(std::move(env)), obs_(env_->obs_dim()), action_(env_->action_dim()) {}

  int obs_dim() const override { return env_->obs_dim(); }
  int action_dim() const override { return env_->action_dim(); }

  StatusOr<EpisodeResult> Run(const tasks::Context& c, Policy& policy, TransitionSink* sink,
                              const std::atomic<bool>* stop) override {
    BTRL_RETURN_IF_ERROR(env_->Reset(c));
    EpisodeResult r;
    Transition t;
    t.obs.resize(obs_.size());
    env_->Observe(t.obs);
    for (int index = 0;; ++index) {
      if (stop != nullptr && stop->load(std::memory_order_relaxed)) {
        return CancelledError("the episode was stopped after " + std::to_string(index) + " steps");
      }
      t.action.resize(action_.size());
      BTRL_RETURN_IF_ERROR(policy.Act(t.obs, t.action));
      const FlatStep step = env_->Step(t.action);
      r.episode_return += step.reward;
      t.next_obs.resize(obs_.size());
      env_->Observe(t.next_obs);
      t.reward = step.reward;
      t.terminal = step.terminal;
      t.index = index;
      if (sink != nullptr) {
        BTRL_RETURN_IF_ERROR(sink->Accept(t));
        ++r.transitions;
      }
      if (step.done()) break;
      std::swap(t.obs, t.next_obs);
    }
    r.outcome = env_->outcome();
    r.steps = env_->steps();
    return r;
  }

 private:
  std::unique_ptr<FlatEnv> env_;
  std::vector<float> obs_, action_;
};

class BtSacMethod final : public Method {
 public:
  std::string_view name() const override { return "bt-sac"; }
  Status Supports(const Task& task) const override { return NeedsParameters(task, name()); }
  StatusOr<std::unique_ptr<EpisodeActor>> NewActor(const Task& task,
                                                    const MethodOptions& o) const override {
    BTRL_RETURN_IF_ERROR(Supports(task));
    auto world = task.NewWorld();
    auto source = std::make_unique<StepBasedSource>(
        task.tree().parameter_space(), task.observed_context_space().size(), world->state_dim(),
        o.one_hot_index ? IndexEncoding::kOneHot : IndexEncoding::kScalar);
    return std::unique_ptr<EpisodeActor>(
        new BtActor<StepBasedSource>(task, std::move(world), std::move(source)));
  }
};

// One decision per episode: pi(c) -> theta (SPEC.md §2.3).
StatusOr<std::unique_ptr<EpisodeActor>> NewEpisodeBasedActor(const Task& task) {
  auto world = task.NewWorld();
  auto source = std::make_unique<EpisodeBasedSource>(task.tree().parameter_space(),
                                                     task.observed_context_space().size());
  return std::unique_ptr<EpisodeActor>(
      new BtActor<EpisodeBasedSource>(task, std::move(world), std::move(source)));
}

class BtSacEpisodeMethod final : public Method {
 public:
  std::string_view name() const override { return "bt-sac-episode"; }
  Status Supports(const Task& task) const override { return NeedsParameters(task, name()); }
  StatusOr<std::unique_ptr<EpisodeActor>> NewActor(const Task& task,
                                                    const MethodOptions&) const override {
    BTRL_RETURN_IF_ERROR(Supports(task));
    return NewEpisodeBasedActor(task);
  }
};

// BT-BO runs the episode-based actor, so a worker serves it unchanged; its learner optimises theta
// per context instead of training a network.
class BtBoMethod final : public Method {
 public:
  std::string_view name() const override { return "bt-bo"; }
  LearnerKind learner_kind() const override { return LearnerKind::kBayesianOptimisation; }
  Status Supports(const Task& task) const override { return NeedsParameters(task, name()); }
  StatusOr<std::unique_ptr<EpisodeActor>> NewActor(const Task& task,
                                                    const MethodOptions&) const override {
    BTRL_RETURN_IF_ERROR(Supports(task));
    return NewEpisodeBasedActor(task);
  }
};

class FlatSacMethod final : public Method {
 public:
  std::string_view name() const override { return "sac"; }
  Status Supports(const Task& task) const override {
    auto env = task.NewFlatEnv();
    if (!env.ok()) return InvalidArgumentError("method sac (flat, no BT): " + env.status().message());
    return Status::Ok();
  }
  StatusOr<std::unique_ptr<EpisodeActor>> NewActor(const Task& task,
                                                    const MethodOptions&) const override {
    auto env = task.NewFlatEnv();
    if (!env.ok()) return InvalidArgumentError("method sac (flat, no BT): " + env.status().message());
    return std::unique_ptr<EpisodeActor>(new FlatActor(std::move(*env)));
  }
};

const std::vector<const Method*>& Methods() {
  static const BtSacMethod bt_sac;
  static const BtSacEpisodeMethod bt_sac_episode;
  static const FlatSacMethod sac;
  static const BtBoMethod bt_bo;
  static const std::vector<const Method*> all{&bt_sac, &bt_sac_episode, &sac, &bt_bo};
  return all;
}

}  // namespace

StatusOr<const Method*> FindMethod(std::string_view name) {
  for (const Method* m : Methods()) {
    if (m->name() == name) return m;
  }
  std::string known;
  for (const Method* m : Methods()) known += (known.empty() ? "" : ", ") + std::string(m->name());
  return InvalidArgumentError("unknown method '" + std::string(name) + "' (known: " + known + ")");
}

std::vector<std::string> MethodNames() {
  std::vector<std::string> out;
  for (const Method* m : Methods()) out.emplace_back(m->name());
  return out;
}

}  // namespace btrl::rollout
