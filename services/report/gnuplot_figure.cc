#include "services/report/gnuplot_figure.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "services/report/sweep_data.h"
#include "services/report/text_file.h"

namespace btrl::report {
namespace {

std::string Num(double v) {
  if (std::isnan(v)) return "NaN";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.10g", v);
  return buf;
}

std::string DataFile(const FigureSpec& f, const FigurePanel& p, const CurveSeries& s) {
  return "data/" + f.stem + "_" + p.slug + "_" + s.cell.method + ".dat";
}

std::string DataText(const FigureSpec& f, const FigurePanel& p, const CurveSeries& s) {
  std::string out = "# " + f.stem + ", " + p.title + ", " + MethodLabel(s.cell.method) + " (task " + s.cell.task +
                    ", n = " + std::to_string(s.cell.num_contexts) + ", K = " + std::to_string(s.cell.num_actions) +
                    "): " + std::to_string(s.seeds_used) + " of " + std::to_string(s.seeds_expected) +
                    " seeds finished\n# episode mean std mean-std mean+std seeds\n";
  for (const CurveBandPoint& pt : s.points) {
    const double sd = pt.std.value_or(0);
    out += std::to_string(pt.episode) + " " + Num(pt.mean) + " " + Num(pt.std.value_or(NAN)) + " " +
           Num(pt.mean - sd) + " " + Num(pt.mean + sd) + " " + std::to_string(pt.n_seeds) + "\n";
  }
  return out;
}

// "BT-SAC (10 seeds)", or "BT-SAC (n = 9 of 10 seeds)" when some are missing.
std::string SeriesTitle(const CurveSeries& s) {
  const std::string label = MethodLabel(s.cell.method);
  if (s.seeds_used >= s.seeds_expected) {
    return label + " (" + std::to_string(s.seeds_used) + (s.seeds_used == 1 ? " seed)" : " seeds)");
  }
  return label + " (n = " + std::to_string(s.seeds_used) + " of " + std::to_string(s.seeds_expected) + " seeds)";
}

// A gnuplot double-quoted string.
std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string MethodColor(const std::string& method) {
  if (method == "bt-sac") return "#1f77b4";
  if (method == "sac") return "#d62728";
  if (method == "bt-bo") return "#2ca02c";
  if (method == "bt-sac-episode") return "#ff7f0e";
  return "#9467bd";
}

std::string GnuplotScript(const FigureSpec& f, const std::string& provenance) {
  const int panels = static_cast<int>(f.panels.size());
  const int cols = panels <= 3 ? std::max(panels, 1) : (panels == 4 ? 2 : 3);
  const int rows = (std::max(panels, 1) + cols - 1) / cols;
  const std::string size = std::to_string(440 * cols) + "," + std::to_string(340 * rows + 50);
  std::string s;
  s += "# " + f.title + "\n";
  s += "# Written by `btrl report` from " + provenance + ". Restyle freely, then re-run in this\n";
  s += "# directory:  gnuplot " + f.stem + ".gp   (writes " + f.stem + ".svg and " + f.stem + ".png)\n";
  s += "# Data columns (data/" + f.stem + "_*.dat): episode mean std mean-std mean+std seeds.\n";
  s += "do for [fmt in \"svg png\"] {\n";
  s += "  if (fmt eq \"svg\") {\n";
  s += "    set terminal svg size " + size + " font \"DejaVu Sans,12\" noenhanced background rgb \"white\"\n";
  s += "  } else {\n";
  s += "    set terminal pngcairo size " + size + " font \"DejaVu Sans,10\" noenhanced background rgb \"white\"\n";
  s += "  }\n";
  s += "  set output \"" + f.stem + ".\" . fmt\n";
  s += "  set multiplot layout " + std::to_string(rows) + "," + std::to_string(cols) + " title " + Quote(f.title) + "\n";
  s += "  set grid back lc rgb \"#dddddd\"\n";
  s += "  set key bottom right font \",9\" samplen 2\n";
  s += "  set xlabel \"training episodes\"\n";
  s += "  set ylabel \"mean return (training contexts)\"\n";
  for (const FigurePanel& p : f.panels) {
    s += "  # ---- " + p.title + "\n";
    s += "  unset arrow\n  unset label\n  set autoscale\n  set key\n";
    s += "  set title " + Quote(p.title) + "\n";
    std::vector<std::string> plots;
    int missing = 0;
    for (const CurveSeries& c : p.series) {
      const std::string color = Quote(MethodColor(c.cell.method));
      if (c.points.empty()) {
        const std::string note = MethodLabel(c.cell.method) + ": no finished seed (n = 0 of " +
                                 std::to_string(c.seeds_expected) + ")";
        const double y = 0.93 - 0.07 * missing++;
        s += "  set label " + std::to_string(missing) + " " + Quote(note) + " at graph 0.03, graph " + Num(y) +
             " textcolor rgb " + color + "\n";
        continue;
      }
      if (c.mean_convergence) {
        s += "  set arrow from " + std::to_string(*c.mean_convergence) + ", graph 0 to " +
             std::to_string(*c.mean_convergence) + ", graph 1 nohead dt 2 lw 1.5 lc rgb " + color + "\n";
      }
      const std::string file = Quote(DataFile(f, p, c));
      plots.push_back(file + " using 1:4:5 with filledcurves fc rgb " + color +
                      " fs transparent solid 0.2 noborder notitle");
      plots.push_back(file + " using 1:2 with lines lw 2 lc rgb " + color + " title " + Quote(SeriesTitle(c)));
    }
    if (plots.empty()) {
      // Nothing to draw: keep the panel (its notes say why) with fixed ranges.
      s += "  set xrange [0:1]\n  set yrange [0:1]\n  unset key\n";
      s += "  plot 2 notitle\n";
      continue;
    }
    bool any_converged = false;
    for (const CurveSeries& c : p.series) any_converged |= !c.points.empty() && c.mean_convergence.has_value();
    if (any_converged) {
      plots.push_back("keyentry with lines dt 2 lw 1.5 lc rgb \"#555555\" title \"convergence (mean curve)\"");
    }
    s += "  plot ";
    for (size_t i = 0; i < plots.size(); ++i) s += (i ? ", \\\n       " : "") + plots[i];
    s += "\n";
  }
  s += "  unset multiplot\n  unset output\n}\n";
  return s;
}

StatusOr<WrittenFigure> WriteGnuplotFigure(const FigureSpec& f, const std::string& dir,
                                           const std::string& provenance) {
  std::error_code ec;
  std::filesystem::create_directories(dir + "/data", ec);
  if (ec) return InternalError("cannot create " + dir + "/data: " + ec.message());
  WrittenFigure w{f.stem + ".gp", f.stem + ".svg", f.stem + ".png", {}};
  for (const FigurePanel& p : f.panels) {
    for (const CurveSeries& c : p.series) {
      if (c.points.empty()) continue;
      const std::string file = DataFile(f, p, c);
      BTRL_RETURN_IF_ERROR(WriteTextFile(dir + "/" + file, DataText(f, p, c)));
      w.data_files.push_back(file);
    }
  }
  BTRL_RETURN_IF_ERROR(WriteTextFile(dir + "/" + w.script, GnuplotScript(f, provenance)));
  return w;
}

}  // namespace btrl::report
