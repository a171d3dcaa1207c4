// Learning curves and their convergence episode (SPEC.md §3): every `eval_every` training episodes
// the deterministic policy is evaluated once on every training context; the curve is the mean
// return. The convergence episode is the first evaluation point e where the curve improved by less
// than 2% over the last 150 episodes. "The curve" is its running best (max over points <= e): a
// single evaluation is one deterministic episode per context, and on the raw curve a dip during
// early exploration (the policy collides more before it collides less) reads as "no improvement"
// and would mark convergence before learning started. Improvement is measured against the running
// best at the latest point at or before e - 150, relative to its magnitude.
//
// Thread safety: values and pure functions.
#pragma once

#include <optional>
#include <vector>

namespace btrl::train {

struct CurvePoint {
  int episode = 0;         // training episodes completed when evaluated
  double mean_return = 0;  // unscaled, over the training contexts
  int collisions = 0;      // training contexts whose evaluation episode collided
  int successes = 0;
};

std::optional<int> ConvergenceEpisode(const std::vector<CurvePoint>& curve, int window = 150,
                                      double threshold = 0.02);

}  // namespace btrl::train
