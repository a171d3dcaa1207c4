#include "workers/rollout/episode_runner.h"

#include <string>

namespace btrl::rollout {

StatusOr<EpisodeSummary> RunEpisode(bt::TreeInstance& instance, EpisodeWorld& world,
                                    int64_t max_ticks) {
  EpisodeSummary s;
  bt::NodeStatus status = bt::NodeStatus::kRunning;
  while (status == bt::NodeStatus::kRunning) {
    if (s.ticks == max_ticks) {
      instance.Halt();
      return FailedPreconditionError("the tree was still running after " + std::to_string(max_ticks) +
                                     " ticks");
    }
    status = instance.Tick();
    ++s.ticks;
    if (!instance.error().ok()) return instance.error();
    world.AfterTick();
  }
  world.Finish(status);
  s.outcome = world.outcome();
  s.steps = world.steps();
  return s;
}

}  // namespace btrl::rollout
