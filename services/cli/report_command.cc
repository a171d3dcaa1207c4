// `btrl report --sweep ID --db FILE --out DIR`: the paper's Table 1 (obstacle2d tasks) or Table 2
// (pivoting), the learning curves (Fig. 4a/4b) and an index.html for one sweep, or several of one
// task as one table (services/report/report.h). A thin adapter: flags in, WriteReport, a summary
// out.
// The database is opened read-only, so a report can be taken while the sweep still runs.
#include <cstdio>

#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "services/report/report.h"

namespace btrl::cli {

int ReportCommand(const std::vector<std::string>& args) {
  std::string db = "btrl.db", out, gnuplot = "gnuplot";
  std::string sweeps;
  bool no_figures = false;
  Flags f("report");
  f.String("db", &db, "the results database (read-only; never created)");
  f.String("sweep", &sweeps,
           "the sweep id (btrl query sweeps lists them), or ids A,B,... of one task reported as one table "
           "(Table 1's columns, or Table 2's rows, run as separate sweeps); required");
  f.String("out", &out, "the report directory (created; its report files are replaced); required");
  f.String("gnuplot", &gnuplot, "the gnuplot program that draws the figures");
  f.Bool("no-figures", &no_figures, "write the figure data and scripts but do not run gnuplot");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("report", "unexpected argument '" + f.positional()[0] + "'", 2);
  if (!f.Given("sweep")) return Fail("report", "--sweep ID is required (btrl query sweeps lists them)", 2);
  if (out.empty()) return Fail("report", "--out DIR is required", 2);

  report::ReportOptions o;
  o.db_path = db;
  auto ids = ParseIdList(sweeps, "--sweep", "a sweep id (want ID or ID,ID,...)");
  if (!ids.ok()) return Fail("report", ids.status().message(), 2);
  o.sweeps = std::move(*ids);
  o.out_dir = out;
  o.gnuplot = no_figures ? "" : gnuplot;
  auto summary = report::WriteReport(o);
  if (!summary.ok()) return FailWith("report", summary.status());
  for (const std::string& note : summary->notes) std::printf("note: %s\n", note.c_str());
  std::printf("wrote %zu files to %s; open %s/index.html\n", summary->files.size(), out.c_str(), out.c_str());
  std::fflush(stdout);
  return 0;
}

}  // namespace btrl::cli
