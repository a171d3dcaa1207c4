// Learning curves and their convergence episode (SPEC.md §3): every `eval_every` training episodes
// the deterministic policy is evaluated once on every training context; the curve is the mean
// return. The convergence episode is the first evaluation point whose improvement over the point
// 150 episodes earlier (the latest point at or before episode e - 150) is below 2% of that point's
// magnitude.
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
