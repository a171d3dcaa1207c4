// WriteReport: `btrl report` — reads one sweep, or several of one task that make one table (the
// columns of Table 1, or the training-set rows of Table 2, run as separate sweeps), from a results
// database (read-only) and writes, into one directory, the paper's Table 1 (table1.md, table1.tex,
// table1.csv) — or, for the pivoting tasks (pivoting-sim, pivoting-hw), Table 2 (table2.md,
// table2.tex, table2.csv) instead —, the learning-curve figures (Fig. 4a / 4b, or the pivoting
// curves per training set: <stem>.svg and <stem>.png drawn by gnuplot from <stem>.gp and
// data/*.dat, with plot.sh re-running them all), the convergence table (convergence.md,
// convergence.csv) and index.html showing all of it with each sweep's config, commit, seeds and
// wall time (sweep_data.h, table1.h, table2.h, learning_curves.h, gnuplot_figure.h, index_html.h
// say what each holds). A table of the other kind left in the directory by an earlier report is
// removed.
//
// Missing or failed seeds are reported, never averaged away: cells and legends say
// "n = 9 of 10", and index.html lists every failed run with its error.
//
// Errors, and what is left behind: a missing database, a non-btrl file, an unknown sweep or sweeps that
// cannot share a report (sweep_data.h: LoadSweeps) are refused before anything is written (kNotFound / kFailedPrecondition / kDataLoss, as
// storage::ResultReader). A report directory that cannot be written is kInternal. When gnuplot
// cannot be run or fails, everything else (tables, data files, scripts, index.html with the
// problem stated) is still written and the status is kFailedPrecondition naming the log
// (gnuplot.log).
//
// Thread safety: writes the files of one directory; do not run two reports into one directory.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace btrl::report {

struct ReportOptions {
  std::string db_path;  // the results database, opened read-only
  std::vector<int64_t> sweeps;  // sweeps.id, one or more
  std::string out_dir;  // created if missing; existing report files in it are replaced
  // The gnuplot executable (looked up on PATH). Empty: write the data and scripts but do not
  // render the figures (index.html says so; not an error).
  std::string gnuplot = "gnuplot";
};

struct ReportSummary {
  std::vector<std::string> files;  // written, relative to out_dir, in writing order
  std::vector<std::string> notes;  // the problems index.html lists (missing seeds, ...)
};

StatusOr<ReportSummary> WriteReport(const ReportOptions& options);

}  // namespace btrl::report
