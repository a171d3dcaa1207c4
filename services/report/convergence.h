// The convergence episode of a learning curve (SPEC.md §3) as the report computes it: the first
// evaluation point e where the curve improved by less than `threshold` (2%) over the last
// `window` (150) episodes. "The curve" is its running best (max over the points <= e), and the
// improvement at e is measured against the running best at the latest point at or before
// e - window, relative to that value's magnitude; a reference of exactly 0 never converges.
//
// This MUST give the same answer as services/train/learning_curve.h's ConvergenceEpisode (the
// trainer's, which prints it after a run): btrl_report may not link btrl_train (it links
// LibTorch), so the rule is implemented here again, and convergence_test.cc checks it on the same
// constructed curves as services/train/learning_curve_test.cc. Change both or neither.
//
// Thread safety: pure functions.
#pragma once

#include <optional>
#include <vector>

namespace btrl::report {

// One point of a learning curve: training episodes completed, and the curve's value (the mean
// return over the training contexts, unscaled; or a mean over seeds).
struct CurveSample {
  int episode = 0;
  double value = 0;
};

// `curve` ordered by episode. nullopt when no point qualifies (too short, or still improving).
std::optional<int> ConvergenceEpisode(const std::vector<CurveSample>& curve, int window = 150,
                                      double threshold = 0.02);

}  // namespace btrl::report
