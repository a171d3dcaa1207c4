// Table 2 of the paper (SPEC.md §2.4) for pivoting sweeps (pivoting-sim, pivoting-hw): the success
// matrix. One row per training set, pi_i, pi_es, pi_el in that order (those with runs or expected
// by a config; per method too when the sweeps have several), one column per box of
// tasks::pivoting::kBoxLengths, headed by its length in cm with one decimal (12.2 ... 20.5). A cell
// is "k/n": k of the row's n finished runs succeeded on that box; the row's 4 training boxes are
// marked (Markdown bold, LaTeX \cellcolor{green!25} as in the paper). The last column is the mean
// ± sample std (n - 1) over the finished runs of the boxes each succeeded on, "14.6 ± 0.5 / 16",
// and says "(n = 4 of 5)" when fewer runs finished than the configs expect, as Table 1 does; a row
// without a finished run has "–" cells. Under the rows, the paper's own rows of the same training
// sets for comparison, one mark per box: Markdown ✓ / ✗, LaTeX \cmark / \xmark (the .tex header
// comment has the two \newcommand lines they need).
//
// A run is finished for this table when its status is finished and its validation rows are exactly
// the 16 boxes (RunData::evaluation_problem is empty). Any other run (failed, pending, running, or
// finished with an evaluation cut short) is a missing seed, never a failure: it is not in n, and
// the report's notes say what happened to it.
//
// Thread safety: values and pure functions.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "services/report/sweep_data.h"
#include "services/report/table1.h"

namespace btrl::report {

inline constexpr int kNumBoxes = 16;  // tasks::pivoting::kBoxLengths.size()

using BoxMarks = std::array<bool, kNumBoxes>;  // one per box, in kBoxLengths order

struct Table2Row {
  std::string training_set;  // pi_i | pi_es | pi_el
  std::string method;
  BoxMarks training_box{};              // the set's 4 boxes
  std::array<int, kNumBoxes> successes{};  // finished runs that succeeded on the box
  // Boxes succeeded per finished run; finished / expected count the runs (seeds).
  SeedStat boxes_succeeded;
  std::optional<BoxMarks> paper;  // the paper's row of this training set (success per box)
};

struct Table2 {
  std::string task;
  bool show_method = false;     // the sweeps have more than one method: a Method column
  std::vector<Table2Row> rows;  // training set (TrainingSetRank), then method (MethodRank)
};

// The table of the sweeps' pivoting cells (cells of other tasks and validation-set cells are left
// out; Table2::task is the first cell's).
Table2 BuildTable2(const SweepData& data);

// The paper's Table 2 row of a named training set: success per box; nullopt for another name.
std::optional<BoxMarks> PaperTable2Row(const std::string& training_set);

// The run's success per box when it is finished for Table 2 (see above); nullopt otherwise.
std::optional<BoxMarks> BoxSuccesses(const RunData& run);

// "12.2": a box's length in cm with one decimal.
std::string BoxCm(int box);

// A table without rows renders as one line saying so.
std::string Table2Markdown(const Table2& t);
// Needs \usepackage{booktabs}, \usepackage[table]{xcolor} and \cmark / \xmark (the header comment
// defines them with pifont).
std::string Table2Latex(const Table2& t);
// One row per (table row, box): training_set, box_cm, successes, runs (finished), is_training_box
// (1/0), paper_success (1/0; empty without a paper row), runs_expected, method. RFC 4180.
std::string Table2Csv(const Table2& t);

// The last column's text, "14.5 ± 0.7 / 16 (n = 1 of 2)".
std::string BoxesSucceededText(const Table2Row& r, bool latex = false);

}  // namespace btrl::report
