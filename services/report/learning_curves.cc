#include "services/report/learning_curves.h"

#include <algorithm>
#include <map>
#include <set>

#include "services/report/convergence.h"
#include "services/report/table1.h"

namespace btrl::report {
namespace {

std::vector<CurveSample> Samples(const std::vector<storage::CurveRow>& curve) {
  std::vector<CurveSample> out;
  for (const storage::CurveRow& p : curve) out.push_back({p.episode, p.mean_return});
  return out;
}

}  // namespace

CurveSeries BuildCurveSeries(const SweepData& data, const CellKey& cell) {
  CurveSeries s;
  s.cell = cell;
  s.seeds_expected = data.ExpectedSeeds(cell);
  std::map<int, std::vector<double>> by_episode;
  for (const RunData* r : data.RunsOf(cell)) {
    if (r->info.status != "finished" || r->curve.empty() || !r->evaluation_problem.empty()) continue;
    ++s.seeds_used;
    s.seed_indices.push_back(r->info.record.seed_index);
    s.seed_convergence.push_back(ConvergenceEpisode(Samples(r->curve)));
    for (const storage::CurveRow& p : r->curve) by_episode[p.episode].push_back(p.mean_return);
  }
  std::vector<CurveSample> mean_curve;
  for (const auto& [episode, values] : by_episode) {
    const SeedStat st = SummarizeSeeds(values, s.seeds_used);
    s.points.push_back({episode, st.finished, *st.mean, st.std});
    mean_curve.push_back({episode, *st.mean});
  }
  s.mean_convergence = ConvergenceEpisode(mean_curve);
  return s;
}

std::vector<FigureSpec> PlanFigures(const SweepData& data) {
  std::vector<CellKey> cells;
  for (const CellKey& c : data.Cells()) {
    if (!c.on_validation) cells.push_back(c);
  }
  auto sorted_methods = [](std::set<std::string> m) {
    std::vector<std::string> v(m.begin(), m.end());
    std::stable_sort(v.begin(), v.end(),
                     [](const std::string& a, const std::string& b) { return MethodRank(a) < MethodRank(b); });
    return v;
  };
  bool has_sac = false, has_episode = false;
  for (const CellKey& c : cells) {
    has_sac |= c.method == "sac";
    has_episode |= c.method == "bt-sac-episode";
  }
  auto find = [&](const std::string& method, int n, int k) -> std::optional<CellKey> {
    for (const CellKey& c : cells) {
      if (c.method == method && c.num_contexts == n && c.num_actions == k) return c;
    }
    return std::nullopt;
  };

  std::vector<FigureSpec> figures;
  std::map<std::pair<int, std::string>, std::vector<CellKey>> by_training_set;  // (rank, name) -> cells
  for (const CellKey& c : cells) {
    if (!c.training_set.empty()) by_training_set[{TrainingSetRank(c.training_set), c.training_set}].push_back(c);
  }
  if (!by_training_set.empty()) {
    // Pivoting: n and K are fixed by the task; what varies is the training set (Table 2's rows).
    FigureSpec f;
    f.stem = "pivoting_curves";
    f.title = "Learning curves per training set (" + cells.front().task + ")";
    f.caption = "Mean return of the deterministic policy on the 4 training boxes, mean \u00b1 std over "
                "seeds; dashed lines: convergence of the mean curve (improvement over the last 150 "
                "episodes < 2%).";
    for (auto& [key, set_cells] : by_training_set) {
      std::stable_sort(set_cells.begin(), set_cells.end(), [](const CellKey& a, const CellKey& b) {
        return MethodRank(a.method) < MethodRank(b.method);
      });
      FigurePanel p{"training set " + key.second, key.second, {}};
      for (const CellKey& c : set_cells) p.series.push_back(BuildCurveSeries(data, c));
      f.panels.push_back(std::move(p));
    }
    figures.push_back(std::move(f));
    return figures;
  }
  if (has_sac || !has_episode) {
    std::map<int, std::set<int>> ns_by_k;
    std::set<std::string> methods;
    for (const CellKey& c : cells) {
      if (c.method == "bt-sac-episode") continue;
      ns_by_k[c.num_actions].insert(c.num_contexts);
      methods.insert(c.method);
    }
    for (const auto& [k, n_set] : ns_by_k) {
      FigureSpec f;
      f.stem = ns_by_k.size() > 1 ? "fig4a-K" + std::to_string(k) : "fig4a";
      f.title = "Fig. 4a: learning curves per training-set size (K = " + std::to_string(k) + ")";
      f.caption = "Mean return of the deterministic policy on the training contexts, mean \u00b1 std over "
                  "seeds; dashed lines: convergence of the mean curve (improvement over the last 150 "
                  "episodes < 2%).";
      for (int n : n_set) {
        FigurePanel p{"n = " + std::to_string(n), "n" + std::to_string(n), {}};
        for (const std::string& m : sorted_methods(methods)) {
          if (auto c = find(m, n, k)) p.series.push_back(BuildCurveSeries(data, *c));
        }
        f.panels.push_back(std::move(p));
      }
      figures.push_back(std::move(f));
    }
  }
  if (has_episode) {
    std::map<int, std::set<int>> ks_by_n;
    for (const CellKey& c : cells) {
      if (c.method == "bt-sac-episode" || c.method == "bt-sac") ks_by_n[c.num_contexts].insert(c.num_actions);
    }
    // Only sizes that have an episode-based cell.
    for (auto it = ks_by_n.begin(); it != ks_by_n.end();) {
      bool any = false;
      for (int k : it->second) any |= find("bt-sac-episode", it->first, k).has_value();
      it = any ? std::next(it) : ks_by_n.erase(it);
    }
    for (const auto& [n, k_set] : ks_by_n) {
      FigureSpec f;
      f.stem = ks_by_n.size() > 1 ? "fig4b-n" + std::to_string(n) : "fig4b";
      f.title = "Fig. 4b: step-based vs episode-based upper-level policy (n = " + std::to_string(n) + ")";
      f.caption = "Step-based (BT-SAC) vs episode-based upper-level policy per number of parameterised "
                  "actions K; mean \u00b1 std over seeds; dashed lines: convergence of the mean curve.";
      for (int k : k_set) {
        FigurePanel p{"K = " + std::to_string(k), "K" + std::to_string(k), {}};
        for (const std::string& m : {std::string("bt-sac"), std::string("bt-sac-episode")}) {
          if (auto c = find(m, n, k)) p.series.push_back(BuildCurveSeries(data, *c));
        }
        f.panels.push_back(std::move(p));
      }
      figures.push_back(std::move(f));
    }
  }
  return figures;
}

}  // namespace btrl::report
