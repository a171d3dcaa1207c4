#include "workers/rollout/evaluation.h"

#include <string>

namespace btrl::rollout {

void Summarize(Evaluation* e) {
  e->mean_return = 0;
  e->collisions = 0;
  e->successes = 0;
  for (const ContextResult& r : e->contexts) {
    e->mean_return += r.episode_return;
    e->collisions += r.outcome == tasks::Outcome::kCollision;
    e->successes += r.outcome == tasks::Outcome::kSuccess;
  }
  if (!e->contexts.empty()) e->mean_return /= static_cast<double>(e->contexts.size());
}

StatusOr<Evaluation> Evaluate(EpisodeActor& actor, Policy& policy,
                              const std::vector<tasks::Context>& contexts) {
  Evaluation e;
  for (size_t i = 0; i < contexts.size(); ++i) {
    auto r = actor.Run(contexts[i], policy, /*sink=*/nullptr);
    if (!r.ok()) return r.status().WithContext("evaluation on context " + std::to_string(i));
    e.contexts.push_back({static_cast<int>(i), contexts[i], r->episode_return, r->outcome, r->steps});
  }
  Summarize(&e);
  return e;
}

}  // namespace btrl::rollout
