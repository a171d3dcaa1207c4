#include "services/report/testing/report_fixture.h"

#include <algorithm>
#include <vector>

#include "core/common/logging.h"
#include "core/tasks/pivoting_rules.h"
#include "storage/result_store.h"

namespace btrl::report::testing {
namespace {

using storage::CheckpointWrite;
using storage::ContextSetKind;
using storage::CurveRow;
using storage::EvaluationRow;
using storage::ResultStore;

constexpr const char* kTable1Config = R"pb(# Table 1 fixture for the report tests.
# commit: 0123abcd
name: "table1-fixture"
task: "obstacle2d"
methods: ["bt-sac", "sac"]
num_contexts: [1, 5]
num_seeds: 3
episodes: 400
)pb";

constexpr const char* kFig4bConfig = R"pb(name: "fig4b-fixture"
task: "obstacle2d-forbidden"
methods: ["bt-sac", "bt-sac-episode"]
num_contexts: [4]
num_actions: [3, 4]
num_seeds: 2
episodes: 400
)pb";

// A column run apart (no commit line): reported together with table1-fixture.
constexpr const char* kSacColumnConfig = R"pb(name: "sac30-fixture"
task: "obstacle2d"
methods: ["sac"]
num_contexts: [30]
num_seeds: 2
episodes: 400
)pb";

std::vector<std::vector<double>> ValidationContexts() {
  return {{0.10, 0.10, 0.30}, {0.20, 0.15, 0.40}, {0.30, 0.20, 0.50}, {0.40, 0.25, 0.25}};
}

std::vector<std::vector<double>> TrainingContexts(int n) {
  std::vector<std::vector<double>> out;
  for (int i = 0; i < n; ++i) out.push_back({0.05 + 0.09 * i, 0.12, 0.35});
  return out;
}

// 4 evaluation rows with the given mean return; the first `collisions` collide.
std::vector<EvaluationRow> Evaluation(double mean, int collisions) {
  const auto contexts = ValidationContexts();
  const double offsets[] = {-30, -10, 10, 30};
  std::vector<EvaluationRow> rows;
  for (int i = 0; i < 4; ++i) {
    rows.push_back({i, contexts[i], mean + offsets[i], i < collisions ? "collision" : "success", 60});
  }
  return rows;
}

// Table 2's sweeps; pi_i's leaves training_set unset (the task's default).
constexpr const char* kPivotingPiIConfig = R"pb(name: "table2-pi_i"
task: "pivoting-sim"
methods: ["bt-sac"]
num_contexts: [4]
context_order: "cycle"
num_seeds: 2
episodes: 400
)pb";

std::string PivotingConfig(const std::string& set) {
  return "name: \"table2-" + set + "\"\ntask: \"pivoting-sim\"\nmethods: [\"bt-sac\"]\nnum_contexts: [4]\n"
         "training_set: \"" + set + "\"\ncontext_order: \"cycle\"\nnum_seeds: 2\nepisodes: 400\n";
}

// The named set's boxes as stored training contexts.
std::vector<std::vector<double>> PivotingTraining(const std::string& set) {
  for (const auto& s : tasks::pivoting::TrainingSets()) {
    if (set == s.name) return {{s.lengths[0]}, {s.lengths[1]}, {s.lengths[2]}, {s.lengths[3]}};
  }
  BTRL_CHECK(false) << "no training set " << set;
  return {};
}

std::vector<std::vector<double>> AllBoxes() {
  std::vector<std::vector<double>> out;
  for (double l : tasks::pivoting::kBoxLengths) out.push_back({l});
  return out;
}

// One evaluation row per box in `boxes` (indices into kBoxLengths): "success" where succeeded.
std::vector<EvaluationRow> BoxEvaluation(const std::vector<int>& boxes, const std::vector<bool>& succeeded) {
  std::vector<EvaluationRow> rows;
  for (int b : boxes) {
    const bool ok = succeeded[b];
    rows.push_back({b, {tasks::pivoting::kBoxLengths[b]}, ok ? 55.0 : 4.0, ok ? "success" : "failure", ok ? 40 : 25});
  }
  return rows;
}

// Points every 20 episodes over [0, last]: 100 rising linearly to `plateau` at episode `p`.
std::vector<CurveRow> Curve(int p, double plateau, int last = 400) {
  std::vector<CurveRow> c;
  for (int e = 0; e <= last; e += 20) {
    const double f = std::min(1.0, static_cast<double>(e) / p);
    c.push_back({e, 100 + (plateau - 100) * f, 0, 4});
  }
  return c;
}

class Builder {
 public:
  explicit Builder(const std::string& path) {
    auto s = ResultStore::Open(path);
    BTRL_CHECK(s.ok()) << s.status();
    store_ = std::move(*s);
  }
  int64_t Sweep(const std::string& name, const std::string& config) {
    auto id = store_->CreateSweep(name, config);
    BTRL_CHECK(id.ok()) << id.status();
    return *id;
  }
  // A run with its context sets; on_validation: training = validation contexts.
  int64_t Run(int64_t sweep, const std::string& task, const std::string& method, int n, int k, int seed,
              bool on_validation = false) {
    return Run(sweep, task, method, n, k, seed, on_validation ? ValidationContexts() : TrainingContexts(n),
               ValidationContexts());
  }
  // A run with the given context sets (an empty one is not stored).
  int64_t Run(int64_t sweep, const std::string& task, const std::string& method, int n, int k, int seed,
              const std::vector<std::vector<double>>& training, const std::vector<std::vector<double>>& validation) {
    auto r = store_->FindOrCreateRun({sweep, task, method, n, k, seed, 100 + seed, "{\"fixture\":1}"});
    BTRL_CHECK(r.ok()) << r.status();
    if (!training.empty()) Check(store_->SetContexts(*r, ContextSetKind::kTraining, training));
    if (!validation.empty()) Check(store_->SetContexts(*r, ContextSetKind::kValidation, validation));
    Check(store_->MarkRunStarted(*r));
    return *r;
  }
  void Checkpoint(int64_t run, std::vector<CurveRow> curve) {
    CheckpointWrite w;
    w.episode = curve.empty() ? 0 : curve.back().episode;
    w.state.assign(4, 's');
    w.curve = std::move(curve);
    w.replay_capacity = 100;
    Check(store_->CommitCheckpoint(run, w));
  }
  void Finish(int64_t run, double mean, int collisions) { Check(store_->FinishRun(run, Evaluation(mean, collisions))); }
  void Finish(int64_t run, const std::vector<EvaluationRow>& rows) { Check(store_->FinishRun(run, rows)); }
  void Fail(int64_t run, const std::string& error) { Check(store_->MarkRunFailed(run, error)); }
  void FinishSweep(int64_t sweep) { Check(store_->FinishSweep(sweep)); }

 private:
  static void Check(const Status& s) { BTRL_CHECK(s.ok()) << s; }
  std::unique_ptr<ResultStore> store_;
};

}  // namespace

ReportFixture BuildReportFixture(const std::string& db_path) {
  Builder b(db_path);
  ReportFixture f;
  f.table1_sweep = b.Sweep("table1-fixture", kTable1Config);
  const std::string task = "obstacle2d";
  auto bt_curve = [](int seed) { return Curve(100 + 20 * seed, 1000 + 10 * seed); };
  auto sac_curve = [](int seed) { return Curve(200 + 40 * seed, 700); };
  const double bt1[] = {1000, 1100, 1200}, sac1[] = {600, 700, 950};
  const int bt1_coll[] = {2, 1, 3}, sac1_coll[] = {4, 3, 4};
  for (int s = 0; s < 3; ++s) {
    int64_t r = b.Run(f.table1_sweep, task, "bt-sac", 1, 3, s);
    b.Checkpoint(r, bt_curve(s));
    b.Finish(r, bt1[s], bt1_coll[s]);
    r = b.Run(f.table1_sweep, task, "sac", 1, 3, s);
    b.Checkpoint(r, sac_curve(s));
    b.Finish(r, sac1[s], sac1_coll[s]);
  }
  const double bt5[] = {1500, 1540}, sac5[] = {1400, 1460};
  const int bt5_coll[] = {0, 1};
  for (int s = 0; s < 2; ++s) {
    int64_t r = b.Run(f.table1_sweep, task, "bt-sac", 5, 3, s);
    b.Checkpoint(r, bt_curve(s));
    b.Finish(r, bt5[s], bt5_coll[s]);
    r = b.Run(f.table1_sweep, task, "sac", 5, 3, s);
    b.Checkpoint(r, sac_curve(s));
    b.Finish(r, sac5[s], 1);
  }
  // bt-sac n=5 seed 2 failed half-way; sac n=5 seed 2 is still running.
  int64_t r = b.Run(f.table1_sweep, task, "bt-sac", 5, 3, 2);
  b.Checkpoint(r, Curve(100, 300, 200));
  b.Fail(r, "worker lost");
  r = b.Run(f.table1_sweep, task, "sac", 5, 3, 2);
  b.Checkpoint(r, Curve(200, 500, 100));
  // Trained on the validation set: bt-sac by its context sets, bt-bo by its method name.
  const double val_bt[] = {1580, 1590, 1600}, val_bo[] = {1610, 1612, 1614};
  for (int s = 0; s < 3; ++s) {
    r = b.Run(f.table1_sweep, task, "bt-sac", 4, 3, s, /*on_validation=*/true);
    b.Checkpoint(r, bt_curve(s));
    b.Finish(r, val_bt[s], 0);
    r = b.Run(f.table1_sweep, task, "bt-bo-on-validation", 4, 3, s);
    b.Finish(r, val_bo[s], 0);
  }

  f.fig4b_sweep = b.Sweep("fig4b-fixture", kFig4bConfig);
  for (int k = 3; k <= 4; ++k) {
    for (int s = 0; s < 2; ++s) {
      r = b.Run(f.fig4b_sweep, "obstacle2d-forbidden", "bt-sac", 4, k, s);
      b.Checkpoint(r, Curve(100 + 20 * s, 1000 - 50 * (k - 3)));
      b.Finish(r, 1300 + 10 * s - 50 * (k - 3), 0);
      r = b.Run(f.fig4b_sweep, "obstacle2d-forbidden", "bt-sac-episode", 4, k, s);
      b.Checkpoint(r, Curve(240 + 40 * (k - 3), 800 - 200 * (k - 3)));
      b.Finish(r, 900 + 10 * s - 200 * (k - 3), k - 2);
    }
  }
  b.FinishSweep(f.fig4b_sweep);

  f.sac_column_sweep = b.Sweep("sac30-fixture", kSacColumnConfig);
  for (int s = 0; s < 2; ++s) {
    r = b.Run(f.sac_column_sweep, task, "sac", 30, 3, s);
    b.Checkpoint(r, sac_curve(s));
    b.Finish(r, 1700 + 100 * s, 0);
  }
  b.FinishSweep(f.sac_column_sweep);
  return f;
}

PivotingFixture BuildPivotingFixture(const std::string& db_path) {
  Builder b(db_path);
  PivotingFixture f;
  const std::string task = "pivoting-sim";
  std::vector<int> all(16);
  for (int i = 0; i < 16; ++i) all[i] = i;
  auto succeeded = [](auto&& pred) {
    std::vector<bool> v(16);
    for (int i = 0; i < 16; ++i) v[i] = pred(i);
    return v;
  };
  auto curve = [](int seed, int last = 400) { return Curve(100 + 20 * seed, 400 + 50 * seed, last); };

  f.pi_i_sweep = b.Sweep("table2-pi_i", kPivotingPiIConfig);
  for (int s = 0; s < 2; ++s) {
    const int64_t r = b.Run(f.pi_i_sweep, task, "bt-sac", 4, 3, s, {}, {});
    b.Checkpoint(r, curve(s));
    b.Finish(r, BoxEvaluation(all, succeeded([s](int i) { return i != 1 && (s == 1 || i != 15); })));
  }
  b.FinishSweep(f.pi_i_sweep);

  f.pi_es_sweep = b.Sweep("table2-pi_es", PivotingConfig("pi_es"));
  int64_t r = b.Run(f.pi_es_sweep, task, "bt-sac", 4, 3, 0, PivotingTraining("pi_es"), AllBoxes());
  b.Checkpoint(r, curve(0));
  b.Finish(r, BoxEvaluation(all, succeeded([](int i) { return i < 10; })));
  r = b.Run(f.pi_es_sweep, task, "bt-sac", 4, 3, 1, PivotingTraining("pi_es"), AllBoxes());
  b.Checkpoint(r, curve(1, 200));
  b.Fail(r, "worker lost");

  f.pi_el_sweep = b.Sweep("table2-pi_el", PivotingConfig("pi_el"));
  r = b.Run(f.pi_el_sweep, task, "bt-sac", 4, 3, 0, PivotingTraining("pi_el"), AllBoxes());
  b.Checkpoint(r, curve(0));
  b.Finish(r, BoxEvaluation(all, succeeded([](int i) { return i >= 4; })));
  r = b.Run(f.pi_el_sweep, task, "bt-sac", 4, 3, 1, PivotingTraining("pi_el"), AllBoxes());
  b.Checkpoint(r, curve(1));
  b.Finish(r, BoxEvaluation({0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11}, succeeded([](int) { return true; })));
  b.FinishSweep(f.pi_el_sweep);
  return f;
}

}  // namespace btrl::report::testing
