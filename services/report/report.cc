#include "services/report/report.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <system_error>

#include "services/report/convergence_table.h"
#include "services/report/gnuplot_figure.h"
#include "services/report/index_html.h"
#include "services/report/learning_curves.h"
#include "services/report/subprocess.h"
#include "services/report/sweep_data.h"
#include "services/report/table1.h"
#include "services/report/table2.h"
#include "services/report/text_file.h"
#include "storage/result_reader.h"

namespace btrl::report {
namespace {

namespace fs = std::filesystem;

std::string NowUtc() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Every cell with fewer finished seeds than expected, with what happened to each missing one (a
// run whose evaluation does not count, RunData::evaluation_problem, is one).
std::vector<std::string> SeedProblems(const SweepData& d) {
  std::vector<std::string> notes;
  for (const CellKey& cell : d.Cells()) {
    const int expected = d.ExpectedSeeds(cell);
    std::map<int, const RunData*> by_seed;
    for (const RunData* r : d.RunsOf(cell)) by_seed[r->info.record.seed_index] = r;
    int finished = 0;
    std::string why;
    for (int s = 0; s < std::max(expected, static_cast<int>(by_seed.size())); ++s) {
      auto it = by_seed.find(s);
      std::string what;
      if (it == by_seed.end()) {
        what = "not in the database";
      } else if (it->second->validation && it->second->evaluation_problem.empty()) {
        ++finished;
        continue;
      } else if (it->second->validation) {
        what = it->second->evaluation_problem;
      } else if (it->second->info.status == "failed") {
        what = "failed" + (it->second->info.error.empty() ? "" : ": " + it->second->info.error);
      } else if (it->second->info.status == "finished") {
        what = "finished without evaluation rows";
      } else {
        what = it->second->info.status;
      }
      why += (why.empty() ? "" : "; ") + ("seed " + std::to_string(s) + " " + what);
    }
    if (finished < expected || !why.empty()) {
      notes.push_back(CellTitle(cell) + ": " + std::to_string(finished) + " of " + std::to_string(expected) +
                      " seeds finished (" + why + ")");
    }
  }
  return notes;
}

std::string PlotScript(const std::vector<IndexFigure>& figures) {
  std::string s =
      "#!/bin/sh\n# Re-draws every figure of this report from its gnuplot script and data (needs gnuplot;\n"
      "# Debian: gnuplot-nox). Written by `btrl report`.\nset -e\ncd \"$(dirname \"$0\")\"\n";
  for (const IndexFigure& f : figures) s += "gnuplot " + f.files.script + "\n";
  return s;
}

bool NonEmptyFile(const std::string& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && fs::file_size(path, ec) > 0 && !ec;
}

}  // namespace

StatusOr<ReportSummary> WriteReport(const ReportOptions& o) {
  if (o.out_dir.empty()) return InvalidArgumentError("the report needs an output directory");
  BTRL_ASSIGN_OR_RETURN(std::unique_ptr<storage::ResultReader> reader, storage::ResultReader::Open(o.db_path));
  BTRL_ASSIGN_OR_RETURN(SweepData data, LoadSweeps(*reader, o.sweeps));
  // Table 1 is of the obstacle2d tasks (rewards and collisions); pivoting sweeps have Table 2, the
  // success per box, instead.
  const bool pivoting = IsPivotingTask(data.Task());
  std::optional<Table1> table1;
  std::optional<Table2> table2;
  if (pivoting) {
    table2 = BuildTable2(data);
  } else {
    table1 = BuildTable1(data);
  }
  std::vector<FigureSpec> figures = PlanFigures(data);
  const std::vector<ConvergenceRow> convergence = BuildConvergenceTable(figures);

  ReportSummary summary;
  summary.notes = SeedProblems(data);
  for (const SweepPart& part : data.sweeps) {
    if (part.config_problem.empty()) continue;
    summary.notes.push_back("the stored config of sweep " + std::to_string(part.sweep.id) +
                            " is not a valid sweep config (" + part.config_problem +
                            "): its expected seeds per cell are taken from the runs stored");
  }

  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) return InternalError("cannot create " + o.out_dir + ": " + ec.message());
  auto write = [&](const std::string& name, const std::string& text) -> Status {
    BTRL_RETURN_IF_ERROR(WriteTextFile(o.out_dir + "/" + name, text));
    summary.files.push_back(name);
    return Status::Ok();
  };
  // A stale table of the other kind from an earlier report into this directory must not pass
  // for this one's.
  for (const char* stale : pivoting ? std::vector<const char*>{"table1.md", "table1.tex", "table1.csv"}
                                    : std::vector<const char*>{"table2.md", "table2.tex", "table2.csv"}) {
    fs::remove(o.out_dir + "/" + stale, ec);
  }
  if (table1) {
    BTRL_RETURN_IF_ERROR(write("table1.md", Table1Markdown(*table1)));
    BTRL_RETURN_IF_ERROR(write("table1.tex", Table1Latex(*table1)));
    BTRL_RETURN_IF_ERROR(write("table1.csv", Table1Csv(*table1)));
  }
  if (table2) {
    BTRL_RETURN_IF_ERROR(write("table2.md", Table2Markdown(*table2)));
    BTRL_RETURN_IF_ERROR(write("table2.tex", Table2Latex(*table2)));
    BTRL_RETURN_IF_ERROR(write("table2.csv", Table2Csv(*table2)));
  }
  BTRL_RETURN_IF_ERROR(write("convergence.md", ConvergenceMarkdown(convergence)));
  BTRL_RETURN_IF_ERROR(write("convergence.csv", ConvergenceCsv(convergence)));

  const std::string provenance = SweepsText(data) + " of " + o.db_path;
  std::vector<IndexFigure> index_figures;
  for (FigureSpec& f : figures) {
    BTRL_ASSIGN_OR_RETURN(WrittenFigure w, WriteGnuplotFigure(f, o.out_dir, provenance));
    summary.files.push_back(w.script);
    for (const std::string& df : w.data_files) summary.files.push_back(df);
    index_figures.push_back({std::move(f), std::move(w), false});
  }
  if (!index_figures.empty()) {
    BTRL_RETURN_IF_ERROR(write("plot.sh", PlotScript(index_figures)));
    fs::permissions(o.out_dir + "/plot.sh", fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
  }

  Status render_status;
  if (o.gnuplot.empty()) {
    if (!index_figures.empty()) summary.notes.push_back("figures not rendered (no gnuplot given); run ./plot.sh");
  } else if (!index_figures.empty()) {
    const std::string log = o.out_dir + "/gnuplot.log";
    fs::remove(log, ec);
    for (IndexFigure& f : index_figures) {
      // Stale images from an earlier report must not pass for this one's.
      fs::remove(o.out_dir + "/" + f.files.svg, ec);
      fs::remove(o.out_dir + "/" + f.files.png, ec);
      auto code = RunProgram({o.gnuplot, f.files.script}, o.out_dir, log);
      std::string problem;
      if (!code.ok()) {
        problem = code.status().message() + " (Debian: apt-get install gnuplot-nox, or deploy/install-deps.sh)";
      } else if (*code != 0) {
        problem = "gnuplot " + f.files.script + " exited with " + std::to_string(*code) + " (see gnuplot.log)";
      } else if (!NonEmptyFile(o.out_dir + "/" + f.files.svg) || !NonEmptyFile(o.out_dir + "/" + f.files.png)) {
        problem = "gnuplot " + f.files.script + " did not write " + f.files.svg + " and " + f.files.png +
                  " (see gnuplot.log)";
      }
      if (problem.empty()) {
        f.rendered = true;
        summary.files.push_back(f.files.svg);
        summary.files.push_back(f.files.png);
      } else {
        summary.notes.push_back("figure " + f.spec.stem + " not rendered: " + problem);
        if (render_status.ok()) render_status = FailedPreconditionError(problem);
      }
    }
  }

  IndexPage page;
  page.data = &data;
  page.table1 = table1 ? &*table1 : nullptr;
  page.table2 = table2 ? &*table2 : nullptr;
  page.convergence = &convergence;
  page.figures = std::move(index_figures);
  page.db_path = o.db_path;
  page.generated_at = NowUtc();
  page.notes = summary.notes;
  BTRL_RETURN_IF_ERROR(write("index.html", RenderIndexHtml(page)));
  if (!render_status.ok()) {
    return render_status.WithContext("figures of " + o.out_dir + " (every other file is written)");
  }
  return summary;
}

}  // namespace btrl::report
