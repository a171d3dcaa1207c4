// Table 1 of the paper (SPEC.md §4) for one sweep: per training-set size (and K, when the sweep
// has several) and method, the mean ± sample std over finished seeds of the validation reward
// (the mean return over the validation contexts) and of the number of validation contexts that
// ended in a collision; then the "trained on the validation set" rows. Rendered as GitHub
// Markdown, LaTeX (booktabs) and CSV.
//
// Cells show the paper's precision: rewards as integers, collisions with one decimal. A cell with
// fewer finished seeds than expected says so, "1163 ± 65 (n = 9 of 10)"; one with none is "–"
// ("--" in LaTeX) plus "(n = 0 of 10)" when seeds were expected; a std over one seed is "–".
// The std is the sample std (n - 1), as the validation_aggregates view computes it.
//
// Thread safety: values and pure functions.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "services/report/sweep_data.h"

namespace btrl::report {

// Mean and sample std over seeds, with how many seeds contributed and were expected.
struct SeedStat {
  int finished = 0;  // seeds with a validation result
  int expected = 0;  // seeds the sweep should have (SweepData::ExpectedSeeds)
  std::optional<double> mean;  // absent when finished == 0
  std::optional<double> std;   // absent when finished < 2
};

// Mean and sample std (n - 1) of the values; std absent for fewer than two values.
SeedStat SummarizeSeeds(const std::vector<double>& values, int expected);

struct Table1Cell {
  std::string method;
  SeedStat reward;
  SeedStat collisions;
};

struct Table1Row {
  int num_contexts = 0;
  int num_actions = 0;
  bool on_validation = false;
  std::vector<Table1Cell> cells;  // one per Table1::methods, same order
};

struct Table1 {
  std::string task;
  std::vector<std::string> methods;  // columns, in MethodRank order
  bool show_k = false;               // the sweep has more than one K: rows are (K, n)
  std::vector<Table1Row> rows;       // (K, n) ascending, then the validation-set rows
};

// The table of every cell of the sweep (all tasks' runs are assumed to share the sweep's task;
// Table1::task is the first cell's).
Table1 BuildTable1(const SweepData& data);

// A sweep without runs renders as one line saying so.
std::string Table1Markdown(const Table1& t);
std::string Table1Latex(const Table1& t);
// One row per (table row, method): task, num_actions, num_contexts, trained_on_validation,
// method, seeds_finished, seeds_expected, reward_mean, reward_std, collisions_mean,
// collisions_std; reals exact (shortest round trip), absent values empty. RFC 4180.
std::string Table1Csv(const Table1& t);

// The text of one cell's statistic as in the Markdown table ("1163 ± 65 (n = 9 of 10)");
// `decimals` 0 for rewards, 1 for collisions.
std::string FormatStat(const SeedStat& s, int decimals, bool latex = false);
// The count FormatStat appends when fewer seeds finished than expected, " (n = 9 of 10)"
// (LaTeX " ($n = 9$ of 10)"); empty otherwise.
std::string SeedCountNote(const SeedStat& s, bool latex = false);
// `s` with LaTeX's special characters _ & % # $ { } escaped (table labels).
std::string LatexEscape(const std::string& s);

}  // namespace btrl::report
