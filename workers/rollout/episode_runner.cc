#include "workers/rollout/episode_runner.h"

#include <string>

namespace btrl::rollout {

StatusOr<EpisodeSummary> RunEpisode(bt::TreeInstance& instance, EpisodeWorld& world,
                                    const RunEpisodeOptions& options) {
  EpisodeSummary s;
  bt::NodeStatus status = bt::NodeStatus::kRunning;
  while (status == bt::NodeStatus::kRunning) {
    if (s.ticks == options.max_ticks) {
      instance.Halt();
      return FailedPreconditionError("the tree was still running after " +
                                     std::to_string(options.max_ticks) + " ticks");
    }
    if (options.stop != nullptr && options.stop->load(std::memory_order_relaxed)) {
      instance.Halt();
      return CancelledError("the episode was stopped after " + std::to_string(s.ticks) + " ticks");
    }
    status = instance.Tick();
    ++s.ticks;
    if (!instance.error().ok()) {
      Status error = instance.error();
      instance.Halt();
      return error;
    }
    world.AfterTick();
  }
  world.Finish(status);
  s.outcome = world.outcome();
  s.steps = world.steps();
  s.reason = world.outcome_reason();
  return s;
}

}  // namespace btrl::rollout
