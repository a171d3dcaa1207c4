// The convergence table that goes with the learning curves: per cell (method, K, n) not trained
// on the validation set, the convergence episode of the mean curve (the dashed line in the
// figures) and, over the finished seeds, the mean ± sample std of each seed's own convergence
// episode with how many seeds converged at all ("9 of 10"). A seed that never converged is
// counted as such and left out of the mean, never given a made-up episode.
//
// Thread safety: values and pure functions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "services/report/learning_curves.h"
#include "services/report/table1.h"

namespace btrl::report {

struct ConvergenceRow {
  CellKey cell;
  int seeds_used = 0, seeds_expected = 0;
  std::optional<int> mean_curve;  // convergence of the mean curve
  SeedStat per_seed;              // finished = seeds that converged, expected = seeds_used
};

// From the series of every figure, in figure order, each cell once.
std::vector<ConvergenceRow> BuildConvergenceTable(const std::vector<FigureSpec>& figures);

// "| Method | K | # contexts | Seeds | Mean curve | Per seed | Converged |" rows; episodes as
// integers, "not converged" / "–" when absent. A pivoting cell's method says its training set,
// "BT-SAC (pi_es)".
std::string ConvergenceMarkdown(const std::vector<ConvergenceRow>& rows);
// task, method, num_actions, num_contexts, seeds_used, seeds_expected, mean_curve_episode,
// seeds_converged, per_seed_mean, per_seed_std, training_set (absent values empty; training_set
// empty but for pivoting cells).
std::string ConvergenceCsv(const std::vector<ConvergenceRow>& rows);

// Cell texts shared by the Markdown and HTML renderings.
std::string SeedsText(int used, int expected);           // "10" or "9 of 10"
std::string EpisodeText(const std::optional<int>& e);    // "340" or "not converged"
std::string PerSeedText(const ConvergenceRow& r);        // "355 ± 40", "–"
std::string ConvergedText(const ConvergenceRow& r);      // "9 of 10"

}  // namespace btrl::report
