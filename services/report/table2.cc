#include "services/report/table2.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/tasks/pivoting_rules.h"
#include "storage/result_table.h"
#include "storage/table_format.h"

namespace btrl::report {
namespace {

static_assert(kNumBoxes == static_cast<int>(tasks::pivoting::kBoxLengths.size()));

constexpr double kLengthTolerance = 1e-6;  // m, as tasks::pivoting::BoxIndex and sweep_data
constexpr const char* kCheck = "\u2713";
constexpr const char* kCross = "\u2717";

std::string Dash(bool latex) { return latex ? "--" : "\u2013"; }

// pi_es -> $\pi_{es}$, as the paper names the policies.
std::string LatexSetName(const std::string& name) {
  if (name.size() > 3 && name.compare(0, 3, "pi_") == 0) return "$\\pi_{" + LatexEscape(name.substr(3)) + "}$";
  return LatexEscape(name);
}

BoxMarks TrainingBoxes(const std::string& training_set) {
  BoxMarks marks{};
  for (const tasks::pivoting::TrainingSet& set : tasks::pivoting::TrainingSets()) {
    if (training_set != set.name) continue;
    for (double l : set.lengths) {
      for (int b = 0; b < kNumBoxes; ++b) marks[b] |= std::abs(tasks::pivoting::kBoxLengths[b] - l) <= kLengthTolerance;
    }
  }
  return marks;
}

std::string CellText(const Table2Row& r, int box, bool latex) {
  if (r.boxes_succeeded.finished == 0) return Dash(latex);
  return std::to_string(r.successes[box]) + "/" + std::to_string(r.boxes_succeeded.finished);
}

// mark + s + mark, appended piecewise (GCC 12 warns, -Wrestrict, on "**" + s).
std::string Wrap(const std::string& s, const char* mark) {
  std::string out = mark;
  out += s;
  out += mark;
  return out;
}

int Count(const BoxMarks& marks) { return static_cast<int>(std::count(marks.begin(), marks.end(), true)); }

std::string PaperTotal(const BoxMarks& paper) {
  return std::to_string(Count(paper)) + " / " + std::to_string(kNumBoxes);
}

// The paper's rows to show under ours: one per training set of the table, in row order.
std::vector<const Table2Row*> PaperRows(const Table2& t) {
  std::vector<const Table2Row*> out;
  std::set<std::string> seen;
  for (const Table2Row& r : t.rows) {
    if (r.paper && seen.insert(r.training_set).second) out.push_back(&r);
  }
  return out;
}

}  // namespace

std::optional<BoxMarks> PaperTable2Row(const std::string& training_set) {
  // The paper's Table 2: pi_i succeeds on every box; pi_es on the 11 shortest (12.2 .. 16.5 cm);
  // pi_el on all but 12.2, 12.5 and 13.0 cm.
  BoxMarks m{};
  for (int b = 0; b < kNumBoxes; ++b) {
    if (training_set == "pi_i") {
      m[b] = true;
    } else if (training_set == "pi_es") {
      m[b] = b < 11;
    } else if (training_set == "pi_el") {
      m[b] = b != 0 && b != 1 && b != 3;
    } else {
      return std::nullopt;
    }
  }
  return m;
}

std::optional<BoxMarks> BoxSuccesses(const RunData& run) {
  if (run.info.status != "finished" || !run.validation || !run.evaluation_problem.empty()) return std::nullopt;
  BoxMarks m{};
  for (const storage::EvaluationRow& row : run.validation->rows) {
    if (row.context_idx < 0 || row.context_idx >= kNumBoxes) return std::nullopt;  // not a pivoting run
    m[row.context_idx] = row.outcome == "success";
  }
  return m;
}

std::string BoxCm(int box) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%.1f", tasks::pivoting::kBoxLengths[box] * 100);
  return buf;
}

Table2 BuildTable2(const SweepData& data) {
  Table2 t;
  std::vector<CellKey> cells;
  std::set<std::string> methods;
  for (const CellKey& c : data.Cells()) {
    if (!IsPivotingTask(c.task) || c.on_validation) continue;
    cells.push_back(c);
    methods.insert(c.method);
  }
  std::stable_sort(cells.begin(), cells.end(), [](const CellKey& a, const CellKey& b) {
    const int ta = TrainingSetRank(a.training_set), tb = TrainingSetRank(b.training_set);
    if (ta != tb) return ta < tb;
    if (a.training_set != b.training_set) return a.training_set < b.training_set;
    return MethodRank(a.method) < MethodRank(b.method);  // Cells() has them by name within a rank
  });
  if (!cells.empty()) t.task = cells.front().task;
  t.show_method = methods.size() > 1;
  for (const CellKey& c : cells) {
    Table2Row row;
    row.training_set = c.training_set;
    row.method = c.method;
    row.training_box = TrainingBoxes(c.training_set);
    row.paper = PaperTable2Row(c.training_set);
    std::vector<double> per_run;
    for (const RunData* r : data.RunsOf(c)) {
      const std::optional<BoxMarks> success = BoxSuccesses(*r);
      if (!success) continue;
      for (int b = 0; b < kNumBoxes; ++b) row.successes[b] += (*success)[b];
      per_run.push_back(Count(*success));
    }
    row.boxes_succeeded = SummarizeSeeds(per_run, data.ExpectedSeeds(c));
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string BoxesSucceededText(const Table2Row& r, bool latex) {
  if (!r.boxes_succeeded.mean) return FormatStat(r.boxes_succeeded, 1, latex);
  SeedStat s = r.boxes_succeeded;
  s.expected = 0;  // the count goes after " / 16"
  return FormatStat(s, 1, latex) + " / " + std::to_string(kNumBoxes) + SeedCountNote(r.boxes_succeeded, latex);
}

std::string Table2Markdown(const Table2& t) {
  if (t.rows.empty()) return "(these sweeps have no pivoting runs)\n";
  auto cell = [](std::string& out, const std::string& text) {
    out += ' ';
    out += text;
    out += " |";
  };
  auto bold = [](const std::string& s, bool on) { return on ? Wrap(s, "**") : s; };
  std::string out = "|";
  cell(out, "Training set / box [cm]");
  if (t.show_method) cell(out, "Method");
  for (int b = 0; b < kNumBoxes; ++b) cell(out, BoxCm(b));
  cell(out, "Boxes succeeded");
  out += "\n|";
  cell(out, ":---");
  if (t.show_method) cell(out, ":---");
  for (int b = 0; b < kNumBoxes; ++b) cell(out, ":---:");
  cell(out, "---:");
  out += "\n";
  for (const Table2Row& r : t.rows) {
    out += "|";
    cell(out, r.training_set);
    if (t.show_method) cell(out, MethodLabel(r.method));
    for (int b = 0; b < kNumBoxes; ++b) cell(out, bold(CellText(r, b, false), r.training_box[b]));
    cell(out, BoxesSucceededText(r));
    out += "\n";
  }
  for (const Table2Row* r : PaperRows(t)) {
    out += "|";
    cell(out, Wrap("Paper: " + r->training_set, "*"));
    if (t.show_method) cell(out, "*BT-SAC*");
    for (int b = 0; b < kNumBoxes; ++b) cell(out, bold((*r->paper)[b] ? kCheck : kCross, r->training_box[b]));
    cell(out, Wrap(PaperTotal(*r->paper), "*"));
    out += "\n";
  }
  return out;
}

std::string Table2Latex(const Table2& t) {
  if (t.rows.empty()) return "% Table 2 (btrl report): these sweeps have no pivoting runs.\n";
  const int lead = t.show_method ? 2 : 1;
  auto shade = [](const std::string& s, bool on) { return on ? "\\cellcolor{green!25}" + s : s; };
  std::string out =
      "% Table 2 (btrl report): per box, runs that succeeded / runs finished; shaded: the training boxes;\n"
      "% last column: boxes succeeded per run, mean $\\pm$ sample std over finished runs. Below: the paper's\n"
      "% rows (\\cmark success, \\xmark failure). Needs \\usepackage{booktabs}, \\usepackage[table]{xcolor} and\n"
      "% \\usepackage{pifont} \\newcommand{\\cmark}{\\ding{51}} \\newcommand{\\xmark}{\\ding{55}}.\n";
  out += "\\begin{tabular}{" + std::string(lead, 'l') + std::string(kNumBoxes, 'c') + "r}\n\\toprule\n";
  out += std::string(lead - 1, '&');
  out += " & \\multicolumn{" + std::to_string(kNumBoxes) + "}{c}{\\textbf{Box length [cm]}} & \\\\\n";
  out += "\\cmidrule(lr){" + std::to_string(lead + 1) + "-" + std::to_string(lead + kNumBoxes) + "}\n";
  out += t.show_method ? "Training set & Method" : "Training set";
  for (int b = 0; b < kNumBoxes; ++b) out += " & " + BoxCm(b);
  out += " & Boxes succeeded \\\\\n\\midrule\n";
  for (const Table2Row& r : t.rows) {
    out += LatexSetName(r.training_set);
    if (t.show_method) out += " & " + LatexEscape(MethodLabel(r.method));
    for (int b = 0; b < kNumBoxes; ++b) out += " & " + shade(CellText(r, b, true), r.training_box[b]);
    out += " & " + BoxesSucceededText(r, true) + " \\\\\n";
  }
  const std::vector<const Table2Row*> paper = PaperRows(t);
  if (!paper.empty()) out += "\\midrule\n";
  for (const Table2Row* r : paper) {
    out += "\\textit{Paper} " + LatexSetName(r->training_set);
    if (t.show_method) out += " & BT-SAC";
    for (int b = 0; b < kNumBoxes; ++b) {
      out += " & " + shade((*r->paper)[b] ? "\\cmark" : "\\xmark", r->training_box[b]);
    }
    out += " & " + PaperTotal(*r->paper) + " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n";
  return out;
}

std::string Table2Csv(const Table2& t) {
  using storage::Cell;
  storage::ResultTable table;
  table.columns = {"training_set", "box_cm", "successes", "runs", "is_training_box", "paper_success",
                   "runs_expected", "method"};
  for (const Table2Row& r : t.rows) {
    for (int b = 0; b < kNumBoxes; ++b) {
      // Whole millimetres / 10, so the CSV has 12.2, not 12.200000000000001.
      const double cm = std::round(tasks::pivoting::kBoxLengths[b] * 1000) / 10;
      table.rows.push_back({Cell(r.training_set), Cell(cm), Cell(int64_t{r.successes[b]}),
                            Cell(int64_t{r.boxes_succeeded.finished}), Cell(int64_t{r.training_box[b] ? 1 : 0}),
                            r.paper ? Cell(int64_t{(*r.paper)[b] ? 1 : 0}) : Cell(std::monostate{}),
                            Cell(int64_t{r.boxes_succeeded.expected}), Cell(r.method)});
    }
  }
  return storage::FormatTable(table, storage::TableFormat::kCsv);
}

}  // namespace btrl::report
