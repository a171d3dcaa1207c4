// The report's index.html: one self-contained page (inline CSS, images by relative path) with the
// sweep's identity (name, task, database, commit, seeds, wall time, run status counts), every
// problem found (missing or failed seeds, an unparseable config, figures not rendered), Table 1
// or (pivoting sweeps) Table 2, every figure, the convergence table, all runs, and the config text
// verbatim.
//
// For automated checks (the headless-browser test) a small inline script, once the page has
// loaded, marks each <img> with data-loaded="true|false" and the <html> element with
// data-images-loaded="<loaded>/<total>", and records the bounding box of the Table 1 and Table 2
// elements (id "table1", "table2") and of every figure image as data-rect="x,y,width,height" (CSS
// pixels, page coordinates).
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <vector>

#include "services/report/convergence_table.h"
#include "services/report/gnuplot_figure.h"
#include "services/report/sweep_data.h"
#include "services/report/table1.h"
#include "services/report/table2.h"

namespace btrl::report {

struct IndexFigure {
  FigureSpec spec;
  WrittenFigure files;
  bool rendered = false;  // the SVG and PNG exist
};

struct IndexPage {
  const SweepData* data = nullptr;
  const Table1* table1 = nullptr;  // shown when set
  const Table2* table2 = nullptr;  // shown when set (pivoting sweeps)
  const std::vector<ConvergenceRow>* convergence = nullptr;
  std::vector<IndexFigure> figures;
  std::string db_path;
  std::string generated_at;        // UTC ISO-8601
  std::vector<std::string> notes;  // problems to show at the top, plain text
};

std::string RenderIndexHtml(const IndexPage& page);

// "&<>\"'" escaped for HTML text and attribute values.
std::string HtmlEscape(const std::string& s);
// 12.3 -> "12.3 s", 4000 -> "1 h 6 min 40 s".
std::string DurationText(double seconds);

}  // namespace btrl::report
