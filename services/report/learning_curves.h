// Learning curves over seeds (the paper's Fig. 4): for each cell, the mean ± sample std over its
// finished seeds of the curve (the deterministic policy's mean return on the training contexts,
// every eval_every episodes), with convergence episodes (convergence.h) of the mean curve and of
// each seed's curve. Only finished runs count (and not one whose evaluation does not,
// RunData::evaluation_problem), as in Tables 1 and 2; how many of the expected seeds
// those are is part of every series, so a missing seed is visible in the legend.
//
// Thread safety: values and pure functions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "services/report/sweep_data.h"

namespace btrl::report {

struct CurveBandPoint {
  int episode = 0;
  int n_seeds = 0;           // finished seeds with a point at this episode
  double mean = 0;
  std::optional<double> std;  // sample std; absent for one seed
};

struct CurveSeries {
  CellKey cell;
  int seeds_used = 0;      // finished runs with a curve
  int seeds_expected = 0;  // SweepData::ExpectedSeeds
  std::vector<CurveBandPoint> points;  // by episode
  std::optional<int> mean_convergence;  // ConvergenceEpisode of the mean curve
  // One entry per seed used, in seed order: that seed's convergence episode (nullopt: none).
  std::vector<std::optional<int>> seed_convergence;
  std::vector<int> seed_indices;  // the seeds used, in order
};

CurveSeries BuildCurveSeries(const SweepData& data, const CellKey& cell);

// One panel of a figure: a title and its series (a series may have no points: its seeds are
// missing, and the figure says so).
struct FigurePanel {
  std::string title;  // "n = 5", "K = 4"
  std::string slug;   // for file names: "n5", "K4"
  std::vector<CurveSeries> series;
};

// A figure to draw: a file stem ("fig4a"), a caption, and its panels.
struct FigureSpec {
  std::string stem;
  std::string title;
  std::string caption;
  std::vector<FigurePanel> panels;
};

// The figures of a sweep, from its cells not trained on the validation set:
//  - Fig. 4a (per K; stem "fig4a", or "fig4a-K<k>" when the sweep has several K): one panel per
//    training-set size n with every method but bt-sac-episode. Drawn when the sweep has a sac
//    cell or no bt-sac-episode cell.
//  - Fig. 4b (per n; stem "fig4b", or "fig4b-n<n>" for several n): one panel per K with bt-sac
//    (step-based) and bt-sac-episode (episode-based). Drawn when the sweep has a bt-sac-episode
//    cell.
//  - For pivoting sweeps (cells with a training set) instead: one figure (stem "pivoting_curves")
//    with one panel per training set (TrainingSetRank order; title "training set pi_es", slug
//    "pi_es") and every method in it.
std::vector<FigureSpec> PlanFigures(const SweepData& data);

}  // namespace btrl::report
