#include "services/report/table1.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>

#include "storage/result_table.h"
#include "storage/table_format.h"

namespace btrl::report {
namespace {

// printf("%.*f") without a "-0" for values that round to zero.
std::string Fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  std::string s = buf;
  if (s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string Dash(bool latex) { return latex ? "--" : "\u2013"; }

struct RowKey {
  bool on_validation;
  int num_actions;
  int num_contexts;
  auto operator<=>(const RowKey&) const = default;
};

std::string RowLabel(const Table1& t, const Table1Row& r, bool latex) {
  if (!r.on_validation) return std::to_string(r.num_contexts);
  int same_k = 0;
  for (const Table1Row& o : t.rows) same_k += o.on_validation && o.num_actions == r.num_actions;
  std::string label = "Trained on validation set";
  if (same_k > 1) label += " (n = " + std::to_string(r.num_contexts) + ")";
  return latex ? "\\textit{" + label + "}" : "*" + label + "*";
}

std::string Italic(const std::string& s, bool on, bool latex) {
  if (!on) return s;
  return latex ? "\\textit{" + s + "}" : "*" + s + "*";
}

// The header labels of the method columns.
std::vector<std::string> MethodHeaders(const Table1& t, const std::string& prefix, bool latex = false) {
  std::vector<std::string> out;
  for (const std::string& m : t.methods) out.push_back(prefix + (latex ? LatexEscape(MethodLabel(m)) : MethodLabel(m)));
  return out;
}

}  // namespace

std::string LatexEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '_' || c == '&' || c == '%' || c == '#' || c == '$' || c == '{' || c == '}') out += '\\';
    out += c;
  }
  return out;
}

SeedStat SummarizeSeeds(const std::vector<double>& values, int expected) {
  SeedStat s;
  s.finished = static_cast<int>(values.size());
  s.expected = expected;
  if (values.empty()) return s;
  double sum = 0;
  for (double v : values) sum += v;
  const double mean = sum / static_cast<double>(values.size());
  s.mean = mean;
  if (values.size() >= 2) {
    // Two passes, like the validation_aggregates view.
    double sq = 0;
    for (double v : values) sq += (v - mean) * (v - mean);
    s.std = std::sqrt(sq / static_cast<double>(values.size() - 1));
  }
  return s;
}

std::string SeedCountNote(const SeedStat& s, bool latex) {
  if (s.expected == 0 || s.finished >= s.expected) return "";
  const std::string n = latex ? "$n = " + std::to_string(s.finished) + "$" : "n = " + std::to_string(s.finished);
  return " (" + n + " of " + std::to_string(s.expected) + ")";
}

std::string FormatStat(const SeedStat& s, int decimals, bool latex) {
  if (!s.mean) return Dash(latex) + SeedCountNote(s, latex);
  const std::string pm = latex ? " $\\pm$ " : " \u00b1 ";
  const std::string std_text = s.std ? Fixed(*s.std, decimals) : Dash(latex);
  return Fixed(*s.mean, decimals) + pm + std_text + SeedCountNote(s, latex);
}

Table1 BuildTable1(const SweepData& data) {
  Table1 t;
  const std::vector<CellKey> cells = data.Cells();
  if (!cells.empty()) t.task = cells.front().task;
  std::set<std::string> methods;
  std::set<int> ks;
  std::set<RowKey> rows;
  for (const CellKey& c : cells) {
    methods.insert(c.method);
    ks.insert(c.num_actions);
    rows.insert({c.on_validation, c.num_actions, c.num_contexts});
  }
  t.methods.assign(methods.begin(), methods.end());
  std::stable_sort(t.methods.begin(), t.methods.end(), [](const std::string& a, const std::string& b) {
    return MethodRank(a) < MethodRank(b);
  });
  t.show_k = ks.size() > 1;
  for (const RowKey& k : rows) {  // regular rows first (on_validation false sorts first)
    Table1Row row{k.num_contexts, k.num_actions, k.on_validation, {}};
    for (const std::string& m : t.methods) {
      const CellKey cell{t.task, m, k.num_contexts, k.num_actions, k.on_validation};
      std::vector<double> rewards, collisions;
      for (const RunData* r : data.RunsOf(cell)) {
        if (!r->validation) continue;
        rewards.push_back(r->validation->mean_return);
        collisions.push_back(r->validation->collisions);
      }
      const int expected = data.ExpectedSeeds(cell);
      row.cells.push_back({m, SummarizeSeeds(rewards, expected), SummarizeSeeds(collisions, expected)});
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string Table1Markdown(const Table1& t) {
  if (t.rows.empty()) return "(this sweep has no runs)\n";
  // Appends one cell (appending piecewise also keeps GCC 12's false -Wrestrict away).
  auto cell = [](std::string& out, const std::string& text) {
    out += ' ';
    out += text;
    out += " |";
  };
  std::vector<std::string> header;
  if (t.show_k) header.push_back("K");
  header.push_back("# contexts");
  for (const std::string& h : MethodHeaders(t, "Reward ")) header.push_back(h);
  for (const std::string& h : MethodHeaders(t, "# collisions ")) header.push_back(h);
  std::string out = "|";
  for (const std::string& h : header) cell(out, h);
  out += "\n|";
  for (size_t i = 0; i < header.size(); ++i) cell(out, i < (t.show_k ? 2u : 1u) ? ":---" : "---:");
  out += "\n";
  for (const Table1Row& r : t.rows) {
    out += "|";
    if (t.show_k) cell(out, std::to_string(r.num_actions));
    cell(out, RowLabel(t, r, false));
    for (const Table1Cell& c : r.cells) cell(out, Italic(FormatStat(c.reward, 0), r.on_validation, false));
    for (const Table1Cell& c : r.cells) cell(out, Italic(FormatStat(c.collisions, 1), r.on_validation, false));
    out += "\n";
  }
  return out;
}

std::string Table1Latex(const Table1& t) {
  if (t.rows.empty()) return "% Table 1 (btrl report): this sweep has no runs.\n";
  const size_t lead = t.show_k ? 2 : 1, m = t.methods.size();
  std::string out = "% Table 1 (btrl report): mean $\\pm$ sample std over seeds. Needs \\usepackage{booktabs}.\n";
  out += "\\begin{tabular}{" + std::string(lead, 'l') + std::string(2 * m, 'c') + "}\n\\toprule\n";
  out += std::string(lead - 1, '&');
  out += " & \\multicolumn{" + std::to_string(m) + "}{c}{\\textbf{Reward}} & \\multicolumn{" +
         std::to_string(m) + "}{c}{\\textbf{\\# collisions}} \\\\\n";
  out += "\\cmidrule(lr){" + std::to_string(lead + 1) + "-" + std::to_string(lead + m) + "} \\cmidrule(lr){" +
         std::to_string(lead + m + 1) + "-" + std::to_string(lead + 2 * m) + "}\n";
  out += t.show_k ? "$K$ & \\# contexts" : "\\# contexts";
  for (int pass = 0; pass < 2; ++pass) {
    for (const std::string& h : MethodHeaders(t, "", true)) out += " & " + h;
  }
  out += " \\\\\n\\midrule\n";
  bool in_validation = false;
  for (const Table1Row& r : t.rows) {
    if (r.on_validation && !in_validation) {
      out += "\\midrule\n";
      in_validation = true;
    }
    if (t.show_k) out += std::to_string(r.num_actions) + " & ";
    out += RowLabel(t, r, true);
    for (const Table1Cell& c : r.cells) out += " & " + Italic(FormatStat(c.reward, 0, true), r.on_validation, true);
    for (const Table1Cell& c : r.cells) {
      out += " & " + Italic(FormatStat(c.collisions, 1, true), r.on_validation, true);
    }
    out += " \\\\\n";
  }
  out += "\\bottomrule\n\\end{tabular}\n";
  return out;
}

std::string Table1Csv(const Table1& t) {
  using storage::Cell;
  auto opt = [](const std::optional<double>& v) { return v ? Cell(*v) : Cell(std::monostate{}); };
  storage::ResultTable table;
  table.columns = {"task", "num_actions", "num_contexts", "trained_on_validation", "method",
                   "seeds_finished", "seeds_expected", "reward_mean", "reward_std",
                   "collisions_mean", "collisions_std"};
  for (const Table1Row& r : t.rows) {
    for (const Table1Cell& c : r.cells) {
      table.rows.push_back({Cell(t.task), Cell(int64_t{r.num_actions}), Cell(int64_t{r.num_contexts}),
                            Cell(int64_t{r.on_validation ? 1 : 0}), Cell(c.method),
                            Cell(int64_t{c.reward.finished}), Cell(int64_t{c.reward.expected}),
                            opt(c.reward.mean), opt(c.reward.std), opt(c.collisions.mean),
                            opt(c.collisions.std)});
    }
  }
  return storage::FormatTable(table, storage::TableFormat::kCsv);
}

}  // namespace btrl::report
