// The gnuplot side of a figure: the data files of its series and a self-contained gnuplot script
// that draws the figure as <stem>.svg and <stem>.png (mean line, mean ± std band, a dashed
// vertical line at each series' convergence episode, a note for every series without a finished
// seed). Everything is written into the report directory so a user can restyle the script and
// re-run `gnuplot <stem>.gp` there (or ./plot.sh for all figures).
//
// Data files (data/<stem>_<panel>_<method>.dat): whitespace-separated columns
//   episode  mean  std  mean-std  mean+std  seeds
// with std "NaN" (and the band collapsed onto the mean) where only one seed has the point.
//
// Thread safety: pure functions, except WriteGnuplotFigure, which writes files.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"
#include "services/report/learning_curves.h"

namespace btrl::report {

struct WrittenFigure {
  std::string script;                   // "<stem>.gp", relative to the report directory
  std::string svg, png;                 // "<stem>.svg", "<stem>.png"
  std::vector<std::string> data_files;  // relative paths
};

// The gnuplot script text for `figure` (data file names as WriteGnuplotFigure writes them).
std::string GnuplotScript(const FigureSpec& figure, const std::string& provenance);

// Writes the data files (creating dir/data) and the script; does not run gnuplot. `provenance`
// goes into the script's header comment ("sweep 3 of btrl.db").
StatusOr<WrittenFigure> WriteGnuplotFigure(const FigureSpec& figure, const std::string& dir,
                                           const std::string& provenance);

// The colour of a method's line and band ("#1f77b4").
std::string MethodColor(const std::string& method);

}  // namespace btrl::report
