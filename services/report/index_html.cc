#include "services/report/index_html.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <set>

namespace btrl::report {
namespace {

constexpr const char* kStyle = R"css(
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 24px; color: #222; background: #fff; }
h1 { font-size: 22px; margin-bottom: 4px; }
h2 { font-size: 18px; margin-top: 28px; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; margin: 8px 0; font-size: 13px; }
th, td { padding: 3px 9px; border-bottom: 1px solid #e4e4e4; text-align: right; white-space: nowrap; }
th { background: #f3f3f3; }
td.l, th.l { text-align: left; }
tr.validation td { font-style: italic; border-top: 2px solid #999; }
#table2 td, #table2 th { text-align: center; padding: 3px 6px; }
#table2 td.l, #table2 th.l { text-align: left; }
#table2 td.r, #table2 th.r { text-align: right; }
#table2 td.train { background: #c6efc6; font-weight: bold; }
tr.paper td { font-style: italic; color: #555; }
tr.paper-first td { border-top: 2px solid #999; }
table.meta th { text-align: left; background: none; font-weight: bold; }
table.meta td { text-align: left; white-space: normal; }
ul.notes li { color: #8a4b00; }
figure { margin: 12px 0 24px 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 13px; color: #444; max-width: 1100px; }
pre { background: #f6f6f6; padding: 8px; font-size: 12px; overflow-x: auto; }
span.status-failed { color: #b00020; font-weight: bold; }
)css";

// Runs after load: see index_html.h (for automated checks; harmless for readers).
constexpr const char* kScript = R"js(
window.addEventListener('load', function () {
  function rect(el) {
    var r = el.getBoundingClientRect();
    el.setAttribute('data-rect', [Math.round(r.left + window.scrollX), Math.round(r.top + window.scrollY),
                                  Math.round(r.width), Math.round(r.height)].join(','));
  }
  var imgs = document.querySelectorAll('img');
  var loaded = 0;
  imgs.forEach(function (img) {
    var ok = img.complete && img.naturalWidth > 0;
    if (ok) loaded++;
    img.setAttribute('data-loaded', ok ? 'true' : 'false');
    rect(img);
  });
  ['table1', 'table2'].forEach(function (id) {
    var t = document.getElementById(id);
    if (t) rect(t);
  });
  document.documentElement.setAttribute('data-images-loaded', loaded + '/' + imgs.length);
});
)js";

std::string Td(const std::string& text, bool left = false) {
  return std::string(left ? "<td class=\"l\">" : "<td>") + HtmlEscape(text) + "</td>";
}

std::string Table1Html(const Table1& t) {
  const size_t m = t.methods.size();
  std::string s = "<table id=\"table1\">\n<tr>";
  if (t.show_k) s += "<th class=\"l\" rowspan=\"2\">K</th>";
  s += "<th class=\"l\" rowspan=\"2\"># contexts</th><th colspan=\"" + std::to_string(m) +
       "\">Reward</th><th colspan=\"" + std::to_string(m) + "\"># collisions</th></tr>\n<tr>";
  for (int pass = 0; pass < 2; ++pass) {
    for (const std::string& method : t.methods) s += "<th>" + HtmlEscape(MethodLabel(method)) + "</th>";
  }
  s += "</tr>\n";
  for (const Table1Row& r : t.rows) {
    s += r.on_validation ? "<tr class=\"validation\">" : "<tr>";
    if (t.show_k) s += Td(std::to_string(r.num_actions), true);
    s += Td(r.on_validation ? "Trained on validation set (n = " + std::to_string(r.num_contexts) + ")"
                            : std::to_string(r.num_contexts),
            true);
    for (const Table1Cell& c : r.cells) s += Td(FormatStat(c.reward, 0));
    for (const Table1Cell& c : r.cells) s += Td(FormatStat(c.collisions, 1));
    s += "</tr>\n";
  }
  return s + "</table>\n";
}

std::string Table2Html(const Table2& t) {
  std::string s = "<table id=\"table2\">\n<tr><th class=\"l\" rowspan=\"2\">Training set</th>";
  if (t.show_method) s += "<th class=\"l\" rowspan=\"2\">Method</th>";
  s += "<th colspan=\"" + std::to_string(kNumBoxes) + "\">Box length [cm]</th>"
       "<th class=\"r\" rowspan=\"2\">Boxes succeeded</th></tr>\n<tr>";
  for (int b = 0; b < kNumBoxes; ++b) s += "<th>" + BoxCm(b) + "</th>";
  s += "</tr>\n";
  auto box = [](const std::string& text, bool training) {
    return std::string(training ? "<td class=\"train\">" : "<td>") + HtmlEscape(text) + "</td>";
  };
  for (const Table2Row& r : t.rows) {
    s += "<tr>" + Td(r.training_set, true);
    if (t.show_method) s += Td(MethodLabel(r.method), true);
    for (int b = 0; b < kNumBoxes; ++b) {
      s += box(r.boxes_succeeded.finished ? std::to_string(r.successes[b]) + "/" +
                                                 std::to_string(r.boxes_succeeded.finished)
                                           : "\u2013",
               r.training_box[b]);
    }
    s += "<td class=\"r\">" + HtmlEscape(BoxesSucceededText(r)) + "</td></tr>\n";
  }
  std::set<std::string> shown;
  for (const Table2Row& r : t.rows) {
    if (!r.paper || !shown.insert(r.training_set).second) continue;
    s += std::string(shown.size() == 1 ? "<tr class=\"paper paper-first\">" : "<tr class=\"paper\">") +
         Td("Paper: " + r.training_set, true);
    if (t.show_method) s += Td("BT-SAC", true);
    int successes = 0;
    for (int b = 0; b < kNumBoxes; ++b) {
      successes += (*r.paper)[b];
      s += box((*r.paper)[b] ? "\u2713" : "\u2717", r.training_box[b]);
    }
    s += "<td class=\"r\">" + std::to_string(successes) + " / " + std::to_string(kNumBoxes) + "</td></tr>\n";
  }
  return s + "</table>\n";
}

std::string ConvergenceHtml(const std::vector<ConvergenceRow>& rows) {
  std::string s =
      "<table id=\"convergence\">\n<tr><th class=\"l\">Method</th><th>K</th><th># contexts</th><th>Seeds</th>"
      "<th>Convergence of the mean curve</th><th>Per seed (mean \u00b1 std)</th><th>Seeds converged</th></tr>\n";
  for (const ConvergenceRow& r : rows) {
    s += "<tr>" + Td(MethodAndSetLabel(r.cell), true) + Td(std::to_string(r.cell.num_actions)) +
         Td(std::to_string(r.cell.num_contexts)) + Td(SeedsText(r.seeds_used, r.seeds_expected)) +
         Td(r.seeds_used ? EpisodeText(r.mean_curve) : "\u2013") + Td(PerSeedText(r)) + Td(ConvergedText(r)) +
         "</tr>\n";
  }
  return s + "</table>\n";
}

std::string RunsHtml(const SweepData& d) {
  // A pivoting run trains on a named set and is judged by its successes, not collisions.
  const bool pivoting = IsPivotingTask(d.Task());
  std::string s =
      "<table id=\"runs\">\n<tr><th>Run</th><th class=\"l\">Method</th><th>K</th><th># contexts</th>"
      "<th class=\"l\">Trained on</th><th>Seed index</th><th>Seed</th><th class=\"l\">Status</th><th>Attempts</th>"
      "<th>Episodes</th><th>Wall time</th><th>Validation reward</th><th>" +
      std::string(pivoting ? "Successes" : "Collisions") + "</th><th class=\"l\">Error</th></tr>\n";
  for (const RunData& r : d.runs) {
    const auto& rec = r.info.record;
    char reward[32] = "";
    if (r.validation) std::snprintf(reward, sizeof(reward), "%.1f", r.validation->mean_return);
    const std::string status_class = r.info.status == "failed" ? "status-failed" : "status";
    const std::string trained_on = !r.cell.training_set.empty() ? r.cell.training_set
                                   : r.cell.on_validation       ? "validation set"
                                                                : "training set";
    s += "<tr>" + Td(std::to_string(r.info.id)) + Td(rec.method, true) + Td(std::to_string(rec.num_actions)) +
         Td(std::to_string(rec.num_contexts)) + Td(trained_on, true) +
         Td(std::to_string(rec.seed_index)) + Td(std::to_string(rec.seed)) + "<td class=\"l\"><span class=\"" +
         status_class + "\">" + HtmlEscape(r.info.status) + "</span></td>" + Td(std::to_string(r.info.attempts)) +
         Td(std::to_string(r.info.episodes)) + Td(r.wall_seconds ? DurationText(*r.wall_seconds) : "") + Td(reward) +
         Td(r.validation ? std::to_string(pivoting ? r.validation->successes : r.validation->collisions) + " of " +
                               std::to_string(r.validation->num_validation)
                         : "") +
         Td(r.info.error.empty() ? r.evaluation_problem : r.info.error, true) + "</tr>\n";
  }
  return s + "</table>\n";
}

std::string MetaRow(const std::string& key, const std::string& value_html) {
  return "<tr><th>" + HtmlEscape(key) + "</th><td>" + value_html + "</td></tr>\n";
}

std::string CommitsHtml(const SweepData& d) {
  std::set<std::string> commits;
  for (const SweepPart& p : d.sweeps) commits.insert(p.commit);
  if (commits.size() == 1 && !commits.begin()->empty()) return "<code>" + HtmlEscape(*commits.begin()) + "</code>";
  if (commits.size() == 1) {
    return "unknown (recorded before btrl stamped sweeps with their commit, and the config text has no "
           "&quot;# commit:&quot; line)";
  }
  std::string s;
  for (const SweepPart& p : d.sweeps) {
    s += (s.empty() ? "" : "; ") + std::string("sweep ") + std::to_string(p.sweep.id) + ": " +
         (p.commit.empty() ? std::string("unknown") : "<code>" + HtmlEscape(p.commit) + "</code>");
  }
  return s;
}

std::string SeedsSummary(const SweepData& d) {
  std::map<int, int64_t> seeds;  // seed index -> seed
  for (const RunData& r : d.runs) seeds.emplace(r.info.record.seed_index, r.info.record.seed);
  std::string s;
  for (const SweepPart& p : d.sweeps) {
    if (!p.config) continue;
    if (d.sweeps.size() > 1) s += "sweep " + std::to_string(p.sweep.id) + ": ";
    s += std::to_string(p.config->num_seeds()) + " per cell (base seed " + std::to_string(p.config->base_seed()) + "); ";
  }
  s += "stored seed index \u2192 seed: ";
  bool first = true;
  for (const auto& [index, seed] : seeds) {
    s += (first ? "" : ", ") + std::to_string(index) + " \u2192 " + std::to_string(seed);
    first = false;
  }
  if (seeds.empty()) s += "none";
  return HtmlEscape(s) + ". Every run's derived stream seeds are in runs.seeds_json.";
}

std::string WallTimeSummary(const SweepData& d) {
  std::string s;
  std::optional<double> first_created, last_finished;
  bool all_finished = true;
  for (const SweepPart& p : d.sweeps) {
    const auto created = ParseUtcTime(p.sweep.created_at), finished = ParseUtcTime(p.sweep.finished_at);
    if (!s.empty()) s += "; ";
    if (d.sweeps.size() > 1) s += "sweep " + std::to_string(p.sweep.id) + " ";
    if (created && finished && *finished >= *created) {
      s += DurationText(*finished - *created) + " (created " + p.sweep.created_at + ", finished " +
           p.sweep.finished_at + ")";
      if (!first_created || *created < *first_created) first_created = created;
      if (!last_finished || *finished > *last_finished) last_finished = finished;
    } else {
      s += "not finished (created " + p.sweep.created_at + ")";
      all_finished = false;
    }
  }
  if (d.sweeps.size() > 1 && all_finished && first_created && last_finished) {
    s += "; together " + DurationText(*last_finished - *first_created) +
         " from the first creation to the last finish";
  }
  if (d.sweeps.size() == 1) s = "sweep " + s;
  double sum = 0;
  int counted = 0;
  for (const RunData& r : d.runs) {
    if (r.wall_seconds) {
      sum += *r.wall_seconds;
      ++counted;
    }
  }
  s += "; " + DurationText(sum) + " summed over " + std::to_string(counted) +
       " finished or failed runs (each from its last start to its end)";
  return HtmlEscape(s);
}

std::string StatusCounts(const SweepData& d) {
  std::map<std::string, int> counts;
  for (const RunData& r : d.runs) ++counts[r.info.status];
  std::string s = std::to_string(d.runs.size()) + " stored";
  for (const char* st : {"finished", "failed", "running", "pending"}) {
    if (counts[st]) s += ", " + std::to_string(counts[st]) + " " + st;
  }
  int expected = 0;
  bool all_configs = true;
  for (const SweepPart& p : d.sweeps) {
    expected += p.expected_runs;
    all_configs &= p.config.has_value();
  }
  if (all_configs && !d.sweeps.empty()) {
    s += std::string(d.sweeps.size() > 1 ? "; the configs expand to " : "; the config expands to ") +
         std::to_string(expected) + " runs";
  }
  return HtmlEscape(s);
}

}  // namespace

std::string HtmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string DurationText(double seconds) {
  char buf[64];
  if (seconds < 60) {
    std::snprintf(buf, sizeof(buf), "%.1f s", seconds);
    return buf;
  }
  const long total = std::lround(seconds);
  const long h = total / 3600, m = total % 3600 / 60, sec = total % 60;
  if (h > 0) {
    std::snprintf(buf, sizeof(buf), "%ld h %ld min %ld s", h, m, sec);
  } else {
    std::snprintf(buf, sizeof(buf), "%ld min %ld s", m, sec);
  }
  return buf;
}

std::string RenderIndexHtml(const IndexPage& p) {
  const SweepData& d = *p.data;
  const std::string title = "btrl report: " + SweepsText(d);
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
                  HtmlEscape(title) + "</title>\n<style>" + kStyle + "</style>\n</head>\n<body>\n";
  s += "<h1>" + HtmlEscape(title) + "</h1>\n";
  s += "<table class=\"meta\" id=\"meta\">\n";
  const std::string task = d.Task();
  s += MetaRow("Task", HtmlEscape(task.empty() ? "(no runs)" : task));
  s += MetaRow("Database", HtmlEscape(p.db_path));
  s += MetaRow("Commit", CommitsHtml(d));
  s += MetaRow("Runs", StatusCounts(d));
  s += MetaRow("Seeds", SeedsSummary(d));
  s += MetaRow("Wall time", WallTimeSummary(d));
  s += MetaRow("Report generated", HtmlEscape(p.generated_at));
  s += "</table>\n";
  if (!p.notes.empty()) {
    s += "<h2>Problems</h2>\n<ul class=\"notes\" id=\"notes\">\n";
    for (const std::string& n : p.notes) s += "<li>" + HtmlEscape(n) + "</li>\n";
    s += "</ul>\n";
  }

  if (p.table1) {
    s += "<h2>Table 1: validation reward and collisions</h2>\n";
    s += "<p>Mean \u00b1 sample std over finished seeds of the mean return over the validation contexts, and of "
         "the number of validation contexts with a collision. A cell with fewer finished seeds than expected says "
         "(n = finished of expected). Also as <a href=\"table1.md\">Markdown</a>, <a href=\"table1.tex\">LaTeX</a>, "
         "<a href=\"table1.csv\">CSV</a>.</p>\n";
    s += Table1Html(*p.table1);
  }
  if (p.table2) {
    s += "<h2>Table 2: pivoting success per box</h2>\n";
    s += "<p>Per box, the runs that succeeded on it over the runs finished with all 16 boxes evaluated (a failed, "
         "unfinished or cut-short run is a missing seed, not a failure); shaded: the training set's boxes; last "
         "column: boxes succeeded per run, mean \u00b1 sample std over the finished runs, with "
         "(n = finished of expected) when seeds are missing. Below, the paper's Table 2 rows of the same training "
         "sets (\u2713 success, \u2717 failure). Also as <a href=\"table2.md\">Markdown</a>, "
         "<a href=\"table2.tex\">LaTeX</a>, <a href=\"table2.csv\">CSV</a>.</p>\n";
    s += Table2Html(*p.table2);
  }

  s += "<h2>Learning curves</h2>\n";
  if (p.figures.empty()) s += "<p>This sweep has no cells to draw learning curves for.</p>\n";
  for (const IndexFigure& f : p.figures) {
    s += "<figure id=\"" + HtmlEscape(f.spec.stem) + "\">\n";
    if (f.rendered) {
      s += "<img src=\"" + HtmlEscape(f.files.svg) + "\" alt=\"" + HtmlEscape(f.spec.title) + "\">\n";
    } else {
      s += "<p class=\"missing\">Not rendered (see Problems); the data and the script are below.</p>\n";
    }
    s += "<figcaption><b>" + HtmlEscape(f.spec.title) + ".</b> " + HtmlEscape(f.spec.caption) + " Files: ";
    if (f.rendered) {
      s += "<a href=\"" + HtmlEscape(f.files.svg) + "\">SVG</a>, <a href=\"" + HtmlEscape(f.files.png) +
           "\">PNG</a>, ";
    }
    s += "<a href=\"" + HtmlEscape(f.files.script) + "\">gnuplot script</a>";
    for (const std::string& df : f.files.data_files) s += ", <a href=\"" + HtmlEscape(df) + "\">" + HtmlEscape(df) + "</a>";
    s += ".</figcaption>\n</figure>\n";
  }
  if (!p.convergence->empty()) {
    s += "<h2>Convergence</h2>\n<p>First evaluation point where the curve's running best improved by less than 2% "
         "over the last 150 episodes; per seed, seeds that never converged are counted, not averaged in. Also "
         "as <a href=\"convergence.md\">Markdown</a>, <a href=\"convergence.csv\">CSV</a>.</p>\n";
    s += ConvergenceHtml(*p.convergence);
  }
  s += "<h2>Runs</h2>\n" + RunsHtml(d);
  s += d.sweeps.size() > 1 ? "<h2>Configs</h2>\n" : "<h2>Config</h2>\n";
  for (size_t i = 0; i < d.sweeps.size(); ++i) {
    const SweepPart& p = d.sweeps[i];
    if (d.sweeps.size() > 1) s += "<h3>" + HtmlEscape(SweepText(p)) + "</h3>\n";
    if (!p.config_problem.empty()) s += "<p>Not a valid sweep config: " + HtmlEscape(p.config_problem) + "</p>\n";
    s += "<pre id=\"" + (i == 0 ? std::string("config") : "config-" + std::to_string(p.sweep.id)) + "\">" +
         HtmlEscape(p.sweep.config_text) + "</pre>\n";
  }
  s += "<script>" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return s;
}

}  // namespace btrl::report
