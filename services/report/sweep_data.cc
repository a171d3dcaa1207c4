#include "services/report/sweep_data.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <map>
#include <set>

#include "core/common/commit_stamp.h"
#include "core/tasks/pivoting_rules.h"
#include "services/config/run_spec.h"
#include "services/config/sweep_config.h"

namespace btrl::report {
namespace {

constexpr std::string_view kValidationSuffix = "-on-validation";
constexpr const char* kDefaultTrainingSet = "pi_i";  // the pivoting tasks' (workers/sim/task.cc)

bool EndsWith(std::string_view s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.substr(s.size() - suffix.size()) == suffix;
}

// The stamp's commit (core/common/commit_stamp.h); without one, the value of the first
// "# commit: <rev>" comment line, trimmed.
std::string CommitFromConfigText(const std::string& text) {
  if (std::string stamped = StampedCommit(text); !stamped.empty()) return stamped;
  size_t pos = 0;
  while (pos < text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + pos, end - pos);
    pos = end + 1;
    size_t i = 0;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i >= line.size() || line[i] != '#') continue;
    ++i;
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    constexpr std::string_view kKey = "commit:";
    if (line.substr(i, kKey.size()) != kKey) continue;
    std::string_view rev = line.substr(i + kKey.size());
    while (!rev.empty() && std::isspace(static_cast<unsigned char>(rev.front()))) rev.remove_prefix(1);
    while (!rev.empty() && std::isspace(static_cast<unsigned char>(rev.back()))) rev.remove_suffix(1);
    if (!rev.empty()) return std::string(rev);
  }
  return "";
}

// The named pivoting training set whose lengths the stored training contexts are (in any order,
// to 1e-6 m); empty when there is none.
std::string TrainingSetOfContexts(const std::vector<std::vector<double>>& contexts) {
  std::vector<double> stored;
  for (const std::vector<double>& c : contexts) {
    if (c.size() != 1) return "";
    stored.push_back(c[0]);
  }
  std::sort(stored.begin(), stored.end());
  for (const tasks::pivoting::TrainingSet& set : tasks::pivoting::TrainingSets()) {
    std::vector<double> lengths(set.lengths.begin(), set.lengths.end());
    std::sort(lengths.begin(), lengths.end());
    if (lengths.size() != stored.size()) continue;
    bool same = true;
    for (size_t i = 0; i < lengths.size(); ++i) same &= std::abs(lengths[i] - stored[i]) <= 1e-6;
    if (same) return set.name;
  }
  return "";
}

// RunData::evaluation_problem of a pivoting run's validation rows (ordered by context_idx).
std::string PivotingEvaluationProblem(const std::vector<storage::EvaluationRow>& rows) {
  constexpr size_t kBoxes = tasks::pivoting::kBoxLengths.size();
  const std::string n = std::to_string(rows.size());
  if (rows.size() < kBoxes) return "finished with " + n + " of " + std::to_string(kBoxes) + " boxes evaluated";
  if (rows.size() > kBoxes) return "finished with " + n + " validation rows, not one per box";
  for (size_t b = 0; b < kBoxes; ++b) {
    const storage::EvaluationRow& row = rows[b];
    if (row.context_idx != static_cast<int>(b)) {
      return "finished with validation rows that are not one per box (context_idx 0 .. 15 once each)";
    }
    if (row.context.size() != 1 || std::abs(row.context[0] - tasks::pivoting::kBoxLengths[b]) > 1e-6) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "finished with validation row %zu not of box %zu (L = %.3f m)", b, b,
                    tasks::pivoting::kBoxLengths[b]);
      return buf;
    }
  }
  return "";
}

// The training set a pivoting sweep's config names (unset: the task's default).
std::string ConfigTrainingSet(const SweepPart& part) {
  if (!part.config || !part.config->has_training_set()) return kDefaultTrainingSet;
  return part.config->training_set();
}

}  // namespace

std::optional<double> ParseUtcTime(const std::string& iso) {
  int y, mo, d, h, mi;
  double s;
  char z = 0;
  if (std::sscanf(iso.c_str(), "%4d-%2d-%2dT%2d:%2d:%lf%c", &y, &mo, &d, &h, &mi, &s, &z) != 7 || z != 'Z') {
    return std::nullopt;
  }
  std::tm tm{};
  tm.tm_year = y - 1900;
  tm.tm_mon = mo - 1;
  tm.tm_mday = d;
  tm.tm_hour = h;
  tm.tm_min = mi;
  tm.tm_sec = 0;
  return static_cast<double>(timegm(&tm)) + s;
}

std::string MethodLabel(const std::string& method) {
  if (method == "bt-sac") return "BT-SAC";
  if (method == "sac") return "SAC";
  if (method == "bt-bo") return "BT-BO";
  if (method == "bt-sac-episode") return "BT-SAC (episode-based)";
  return method;
}

std::string MethodAndSetLabel(const CellKey& c) {
  return MethodLabel(c.method) + (c.training_set.empty() ? "" : " (" + c.training_set + ")");
}

std::string CellTitle(const CellKey& c) {
  return MethodLabel(c.method) + ", n = " + std::to_string(c.num_contexts) + ", K = " + std::to_string(c.num_actions) +
         (c.on_validation ? " (trained on the validation set)" : "") +
         (c.training_set.empty() ? "" : ", training set " + c.training_set);
}

bool IsPivotingTask(const std::string& task) { return task == "pivoting-sim" || task == "pivoting-hw"; }

int MethodRank(const std::string& method) {
  static const char* const kOrder[] = {"bt-sac", "sac", "bt-bo", "bt-sac-episode"};
  for (int i = 0; i < 4; ++i) {
    if (method == kOrder[i]) return i;
  }
  return 4;
}

int TrainingSetRank(const std::string& training_set) {
  const auto sets = tasks::pivoting::TrainingSets();
  for (size_t i = 0; i < sets.size(); ++i) {
    if (training_set == sets[i].name) return static_cast<int>(i);
  }
  return static_cast<int>(sets.size());
}

std::string SweepText(const SweepPart& part) {
  return "sweep " + std::to_string(part.sweep.id) + " (" + part.sweep.name + ")";
}

std::string SweepsText(const SweepData& data) {
  if (data.sweeps.size() == 1) return SweepText(data.sweeps.front());
  std::string s = "sweeps ";
  for (size_t i = 0; i < data.sweeps.size(); ++i) {
    s += (i ? ", " : "") + std::to_string(data.sweeps[i].sweep.id) + " (" + data.sweeps[i].sweep.name + ")";
  }
  return s;
}

int SweepData::ExpectedSeeds(const CellKey& cell) const {
  if (auto it = expected_seeds.find(cell); it != expected_seeds.end()) return it->second;
  int expected = 0;
  for (const RunData* r : RunsOf(cell)) expected = std::max(expected, r->info.record.seed_index + 1);
  return expected;
}

std::vector<const RunData*> SweepData::RunsOf(const CellKey& cell) const {
  std::vector<const RunData*> out;
  for (const RunData& r : runs) {
    if (r.cell == cell) out.push_back(&r);
  }
  std::sort(out.begin(), out.end(), [](const RunData* a, const RunData* b) {
    return a->info.record.seed_index < b->info.record.seed_index;
  });
  return out;
}

std::vector<CellKey> SweepData::Cells() const {
  std::set<CellKey> cells(expected_cells.begin(), expected_cells.end());
  for (const RunData& r : runs) cells.insert(r.cell);
  return {cells.begin(), cells.end()};
}

std::string SweepData::Task() const {
  const std::vector<CellKey> cells = Cells();
  return cells.empty() ? "" : cells.front().task;
}

namespace {

// Appends sweep `sweep`'s part, expected cells and runs to `data`.
Status AppendSweep(storage::ResultReader& reader, int64_t sweep, SweepData& data) {
  storage::RunFilter filter{.sweep = sweep};
  BTRL_ASSIGN_OR_RETURN(std::vector<storage::SweepInfo> sweeps, reader.Sweeps(filter));
  if (sweeps.size() != 1) return NotFoundError("sweep " + std::to_string(sweep) + " does not exist");
  SweepPart part;
  part.sweep = std::move(sweeps.front());
  part.commit = CommitFromConfigText(part.sweep.config_text);

  if (part.sweep.config_text.empty()) {
    part.config_problem = "no config text was stored with this sweep";
  } else {
    auto loaded = config::SweepConfigFromText(part.sweep.config_text, "sweeps.config_text");
    if (!loaded.ok()) {
      part.config_problem = loaded.status().message();
    } else {
      part.config = loaded->config;
      BTRL_ASSIGN_OR_RETURN(std::vector<config::RunSpec> specs, config::ExpandRuns(loaded->config));
      part.expected_runs = static_cast<int>(specs.size());
      // A sweep with training_set "validation" trains every run on the validation contexts; its
      // runs are recognised by their context sets below, so its expected cells say so too.
      const bool on_validation = loaded->config.training_set() == config::kValidationTrainingSet;
      for (const config::RunSpec& s : specs) {
        CellKey k{s.task, s.method, s.num_contexts, s.num_actions, on_validation,
                  IsPivotingTask(s.task) ? ConfigTrainingSet(part) : ""};
        auto [it, added] = data.expected_seeds.emplace(k, loaded->config.num_seeds());
        if (added) {
          data.expected_cells.push_back(std::move(k));
        } else {
          it->second = std::max(it->second, loaded->config.num_seeds());
        }
      }
    }
  }
  data.sweeps.push_back(std::move(part));

  BTRL_ASSIGN_OR_RETURN(std::vector<storage::RunInfo> runs, reader.Runs(filter));
  BTRL_ASSIGN_OR_RETURN(std::vector<storage::RunEvaluation> evals, reader.Evaluations(filter));
  BTRL_ASSIGN_OR_RETURN(std::vector<storage::RunCurvePoint> curves, reader.Curves(filter));
  std::map<int64_t, std::vector<const storage::EvaluationRow*>> evals_by_run;
  for (const auto& e : evals) evals_by_run[e.run_id].push_back(&e.row);
  std::map<int64_t, std::vector<storage::CurveRow>> curve_by_run;
  for (const auto& p : curves) curve_by_run[p.run_id].push_back(p.point);

  for (storage::RunInfo& info : runs) {
    RunData r;
    const storage::RunRecord& rec = info.record;
    std::string method = rec.method;
    bool on_validation = false;
    std::string training_set;
    if (EndsWith(method, kValidationSuffix) && method.size() > kValidationSuffix.size()) {
      method.resize(method.size() - kValidationSuffix.size());
      on_validation = true;
    } else {
      BTRL_ASSIGN_OR_RETURN(auto training, reader.Contexts(info.id, storage::ContextSetKind::kTraining));
      BTRL_ASSIGN_OR_RETURN(auto validation, reader.Contexts(info.id, storage::ContextSetKind::kValidation));
      on_validation = !training.empty() && training == validation;
      if (IsPivotingTask(rec.task)) training_set = TrainingSetOfContexts(training);
    }
    if (IsPivotingTask(rec.task) && training_set.empty()) training_set = ConfigTrainingSet(data.sweeps.back());
    r.cell = {rec.task, method, rec.num_contexts, rec.num_actions, on_validation, training_set};
    if (info.status == "finished") {
      if (auto it = evals_by_run.find(info.id); it != evals_by_run.end() && !it->second.empty()) {
        RunValidation v;
        double sum = 0;
        for (const storage::EvaluationRow* e : it->second) {
          sum += e->episode_return;
          v.collisions += e->outcome == "collision";
          v.successes += e->outcome == "success";
          v.rows.push_back(*e);
        }
        std::stable_sort(v.rows.begin(), v.rows.end(), [](const storage::EvaluationRow& a, const storage::EvaluationRow& b) {
          return a.context_idx < b.context_idx;
        });
        v.num_validation = static_cast<int>(it->second.size());
        v.mean_return = sum / v.num_validation;
        if (IsPivotingTask(rec.task)) r.evaluation_problem = PivotingEvaluationProblem(v.rows);
        r.validation = std::move(v);
      }
    }
    if (auto it = curve_by_run.find(info.id); it != curve_by_run.end()) r.curve = std::move(it->second);
    const auto started = ParseUtcTime(info.started_at), finished = ParseUtcTime(info.finished_at);
    if (started && finished && *finished >= *started) r.wall_seconds = *finished - *started;
    r.info = std::move(info);
    data.runs.push_back(std::move(r));
  }
  return Status::Ok();
}

}  // namespace

StatusOr<SweepData> LoadSweep(storage::ResultReader& reader, int64_t sweep) {
  return LoadSweeps(reader, {sweep});
}

StatusOr<SweepData> LoadSweeps(storage::ResultReader& reader, const std::vector<int64_t>& sweeps) {
  if (sweeps.empty()) return InvalidArgumentError("a report needs at least one sweep");
  SweepData data;
  std::map<CellKey, int64_t> sweep_of_cell;  // the sweep whose runs a cell holds
  std::string task;                          // the first sweep's that has one
  int64_t task_sweep = 0;
  for (int64_t id : sweeps) {
    for (const SweepPart& p : data.sweeps) {
      if (p.sweep.id == id) return InvalidArgumentError("sweep " + std::to_string(id) + " is asked for twice");
    }
    const size_t first_run = data.runs.size();
    BTRL_RETURN_IF_ERROR(AppendSweep(reader, id, data));
    std::set<std::string> tasks;
    if (data.sweeps.back().config) tasks.insert(data.sweeps.back().config->task());
    for (size_t i = first_run; i < data.runs.size(); ++i) {
      const CellKey& cell = data.runs[i].cell;
      tasks.insert(cell.task);
      // Two sweeps' runs in one cell would be averaged as if they were more seeds.
      auto [it, added] = sweep_of_cell.emplace(cell, id);
      if (!added && it->second != id) {
        return InvalidArgumentError("sweeps " + std::to_string(it->second) + " and " + std::to_string(id) +
                                    " both have runs of " + CellTitle(cell) + ": report them apart");
      }
    }
    for (const std::string& t : tasks) {
      if (task.empty()) {
        task = t;
        task_sweep = id;
      } else if (t != task) {
        return InvalidArgumentError("sweep " + std::to_string(id) + " is of task " + t + ", sweep " +
                                    std::to_string(task_sweep) + " of " + task + ": report them apart");
      }
    }
  }
  return data;
}

}  // namespace btrl::report
