#include "workers/rollout/run_plan.h"

#include <sstream>

namespace btrl::rollout {

std::string_view ContextOrderName(ContextOrder o) {
  return o == ContextOrder::kCycle ? "cycle" : "uniform";
}

StatusOr<ContextOrder> ParseContextOrder(std::string_view name) {
  if (name == "uniform") return ContextOrder::kUniform;
  if (name == "cycle") return ContextOrder::kCycle;
  return InvalidArgumentError("context_order must be uniform or cycle, got '" + std::string(name) + "'");
}

SeedPlan DeriveSeeds(int64_t seed, int num_contexts) {
  const Rng root(static_cast<uint64_t>(seed));
  return {
      .contexts = root.Derive({"contexts", num_contexts}).seed(),
      .init = root.Derive({"init"}).seed(),
      .episodes = root.Derive({"episodes"}).seed(),
      .replay = root.Derive({"replay"}).seed(),
      .update = root.Derive({"update"}).seed(),
  };
}

std::string SeedsJson(int64_t seed, const SeedPlan& s) {
  std::ostringstream os;
  os << "{\"seed\":" << seed << ",\"contexts\":" << s.contexts << ",\"init\":" << s.init
     << ",\"episodes\":" << s.episodes << ",\"replay\":" << s.replay << ",\"update\":" << s.update
     << ",\"episode_streams\":\"Rng(episodes).Derive({episode, name})\"}";
  return os.str();
}

int RunPlan::ContextIndexForEpisode(int64_t episode) const {
  const uint64_t n = training.size();
  if (order == ContextOrder::kCycle) return static_cast<int>(static_cast<uint64_t>(episode) % n);
  Rng r = Rng(seeds.episodes).Derive({episode, "context"});
  return static_cast<int>(r.UniformInt(n));
}

Rng RunPlan::ExploreStream(int64_t episode) const {
  return Rng(seeds.episodes).Derive({episode, "explore"});
}

RunPlan MakeRunPlan(const tasks::ContextSpace& space, int64_t seed, int num_contexts,
                    int num_validation, uint64_t validation_seed, ContextOrder order) {
  RunPlan p;
  p.seed = seed;
  p.seeds = DeriveSeeds(seed, num_contexts);
  p.order = order;
  Rng contexts_rng(p.seeds.contexts);
  p.training = space.LatinHypercube(num_contexts, contexts_rng);
  Rng validation_rng = Rng(validation_seed).Derive({"validation", num_validation});
  p.validation = space.LatinHypercube(num_validation, validation_rng);
  return p;
}

StatusOr<RunPlan> MakeRunPlan(const Task& task, int64_t seed, int num_contexts, int num_validation,
                              uint64_t validation_seed, ContextOrder order) {
  const std::optional<FixedContexts> fixed = task.fixed_contexts();
  if (!fixed.has_value()) {
    return MakeRunPlan(task.context_space(), seed, num_contexts, num_validation, validation_seed,
                       order);
  }
  if (num_contexts != static_cast<int>(fixed->training.size())) {
    return InvalidArgumentError("task " + task.name() + " trains on its set " + fixed->training_set +
                                " of " + std::to_string(fixed->training.size()) +
                                " contexts; the number of contexts must be " +
                                std::to_string(fixed->training.size()) + ", got " +
                                std::to_string(num_contexts));
  }
  RunPlan p;
  p.seed = seed;
  p.seeds = DeriveSeeds(seed, num_contexts);
  p.order = order;
  p.training = fixed->training;
  p.validation = fixed->validation;
  return p;
}

}  // namespace btrl::rollout
