// PolicySnapshot: the weights of a SAC actor at one policy version, as plain floats, so it can
// cross a process boundary (DDS, a checkpoint, a file) without LibTorch. A SacPolicy loads it.
//
// Thread safety: a value.
#pragma once

#include <cstdint>
#include <vector>

namespace btrl::rl {

struct PolicySnapshot {
  int64_t version = 0;          // who publishes it says what counts (see services/learner)
  int obs_dim = 0;
  int action_dim = 0;           // the actor's head has 2 * action_dim outputs: [mean | log std]
  std::vector<int64_t> hidden;  // MLP widths
  float log_std_min = -20.0f;
  float log_std_max = 2.0f;
  std::vector<float> actor;     // flat parameters in core/rl/mlp.h's layout
};

}  // namespace btrl::rl
