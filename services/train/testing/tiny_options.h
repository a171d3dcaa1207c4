// Test helper: trainer options at tiny budgets — 3 training and 4 validation contexts, [32, 32]
// networks, batch 32, 20 warm-up transitions — so a whole run takes a fraction of a second; and
// bt-bo's (cycle order, 4 Latin-hypercube points, a few evaluations per context). Tests override
// the fields they exercise.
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

inline TrainOptions TinyBoOptions(int evaluations_per_context = 8, int eval_every = 6) {
  TrainOptions o = TinyOptions("bt-bo", 3 * evaluations_per_context, eval_every);
  o.context_order = rollout::ContextOrder::kCycle;
  o.bo_initial_points = 4;
  return o;
}

}  // namespace btrl::train::testing
