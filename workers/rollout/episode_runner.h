// RunEpisode: ticks a tree instance against its world until the root succeeds or fails — one
// episode of a BT policy — then lets the world settle the outcome.
//
// Thread safety: none; runs on the caller's thread.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "core/bt/tree_instance.h"
#include "core/common/status.h"
#include "workers/rollout/episode_world.h"

namespace btrl::rollout {

struct EpisodeSummary {
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int64_t ticks = 0;
  int steps = 0;  // world.steps() at the end
  std::string reason;  // world.outcome_reason() at the end
};

struct RunEpisodeOptions {
  int64_t max_ticks = 1000000;              // a tree still running after this many ticks fails
  const std::atomic<bool>* stop = nullptr;  // checked before every tick; true ends the episode
};

// Fails if the instance reports a runtime error (e.g. the parameter source failed: the message
// names it), if the root is still running after max_ticks (a tree that never ends), or with
// Cancelled when *stop became true. In every failure the tree is halted first, so no motion is left
// running (on a robot, a halted action node stops its motion), and world.Finish is not called.
StatusOr<EpisodeSummary> RunEpisode(bt::TreeInstance& instance, EpisodeWorld& world,
                                    const RunEpisodeOptions& options = {});

}  // namespace btrl::rollout
