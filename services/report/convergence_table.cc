#include "services/report/convergence_table.h"

#include <set>

#include "storage/result_table.h"
#include "storage/table_format.h"

namespace btrl::report {

std::vector<ConvergenceRow> BuildConvergenceTable(const std::vector<FigureSpec>& figures) {
  std::vector<ConvergenceRow> rows;
  std::set<CellKey> seen;
  for (const FigureSpec& f : figures) {
    for (const FigurePanel& p : f.panels) {
      for (const CurveSeries& s : p.series) {
        if (!seen.insert(s.cell).second) continue;
        std::vector<double> episodes;
        for (const auto& e : s.seed_convergence) {
          if (e) episodes.push_back(*e);
        }
        rows.push_back({s.cell, s.seeds_used, s.seeds_expected, s.mean_convergence,
                        SummarizeSeeds(episodes, s.seeds_used)});
      }
    }
  }
  return rows;
}

std::string SeedsText(int used, int expected) {
  if (used >= expected) return std::to_string(used);
  return std::to_string(used) + " of " + std::to_string(expected);
}

std::string EpisodeText(const std::optional<int>& e) { return e ? std::to_string(*e) : "not converged"; }

std::string PerSeedText(const ConvergenceRow& r) {
  SeedStat s = r.per_seed;
  s.expected = 0;  // the count is its own column
  return FormatStat(s, 0);
}

std::string ConvergedText(const ConvergenceRow& r) {
  return std::to_string(r.per_seed.finished) + " of " + std::to_string(r.seeds_used);
}

std::string ConvergenceMarkdown(const std::vector<ConvergenceRow>& rows) {
  std::string out =
      "| Method | K | # contexts | Seeds | Convergence of the mean curve | Per seed (mean \u00b1 std) | "
      "Seeds converged |\n| :--- | ---: | ---: | ---: | ---: | ---: | ---: |\n";
  for (const ConvergenceRow& r : rows) {
    out += "| " + MethodAndSetLabel(r.cell) + " | " + std::to_string(r.cell.num_actions) + " | " +
           std::to_string(r.cell.num_contexts) + " | " + SeedsText(r.seeds_used, r.seeds_expected) + " | " +
           (r.seeds_used ? EpisodeText(r.mean_curve) : "\u2013") + " | " + PerSeedText(r) + " | " +
           ConvergedText(r) + " |\n";
  }
  return out;
}

std::string ConvergenceCsv(const std::vector<ConvergenceRow>& rows) {
  using storage::Cell;
  storage::ResultTable t;
  t.columns = {"task", "method", "num_actions", "num_contexts", "seeds_used", "seeds_expected",
               "mean_curve_episode", "seeds_converged", "per_seed_mean", "per_seed_std", "training_set"};
  auto opt = [](const std::optional<double>& v) { return v ? Cell(*v) : Cell(std::monostate{}); };
  for (const ConvergenceRow& r : rows) {
    t.rows.push_back({Cell(r.cell.task), Cell(r.cell.method), Cell(int64_t{r.cell.num_actions}),
                      Cell(int64_t{r.cell.num_contexts}), Cell(int64_t{r.seeds_used}),
                      Cell(int64_t{r.seeds_expected}),
                      r.mean_curve ? Cell(int64_t{*r.mean_curve}) : Cell(std::monostate{}),
                      Cell(int64_t{r.per_seed.finished}), opt(r.per_seed.mean), opt(r.per_seed.std),
                      Cell(r.cell.training_set)});
  }
  return storage::FormatTable(t, storage::TableFormat::kCsv);
}

}  // namespace btrl::report
