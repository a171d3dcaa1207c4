// RunEpisode: ticks a tree instance against its world until the root succeeds or fails — one
// episode of a BT policy — then lets the world settle the outcome.
//
// Thread safety: none; runs on the caller's thread.
#pragma once

#include <cstdint>

#include "core/bt/tree_instance.h"
#include "core/common/status.h"
#include "workers/rollout/episode_world.h"

namespace btrl::rollout {

struct EpisodeSummary {
  tasks::Outcome outcome = tasks::Outcome::kRunning;
  int64_t ticks = 0;
  int steps = 0;  // world.steps() at the end
};

// Fails if the instance reports a runtime error (e.g. the parameter source failed: the message
// names it) or if the root is still running after max_ticks (a tree that never ends).
StatusOr<EpisodeSummary> RunEpisode(bt::TreeInstance& instance, EpisodeWorld& world,
                                    int64_t max_ticks = 1000000);

}  // namespace btrl::rollout
