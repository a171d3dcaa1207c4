// Test helper: trainer options at tiny budgets — 3 training and 4 validation contexts, [32, 32]
// networks, batch 32, 20 warm-up transitions — so a whole run takes a fraction of a second. Tests
// override the fields they exercise.
#pragma once

#include <string>

#include "services/train/trainer.h"

namespace btrl::train::testing {

inline TrainOptions TinyOptions(std::string method = "bt-sac", int episodes = 40, int eval_every = 20) {
  TrainOptions o;
  o.method = method;
  o.num_contexts = 3;
  o.episodes = episodes;
  o.eval_every = eval_every;
  o.num_validation = 4;
  o.batch_size = 32;
  o.hidden = {32, 32};
  o.learning_starts = 20;
  return o;
}

}  // namespace btrl::train::testing
