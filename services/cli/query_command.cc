// `btrl query` (typed, filtered views of a results database) and `btrl sql` (one read-only SQL
// statement). Both open the database read-only: safe while a run writes it, and they never create
// or change a file. Results go to stdout in the chosen format; errors to stderr.
#include <algorithm>
#include <charconv>
#include <cstdio>
#include <map>

#include "core/common/commit_stamp.h"
#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "storage/result_reader.h"
#include "storage/table_format.h"

namespace btrl::cli {
namespace {

using storage::Cell;
using storage::ResultReader;
using storage::ResultTable;
using storage::RunFilter;
using storage::RunInfo;

constexpr const char* kKinds =
    "sweeps | config | runs | curves | evals | episodes | aggregates | curve-aggregates";

Cell Text(const std::string& s) { return s.empty() ? Cell(std::monostate{}) : Cell(s); }
Cell Int(int64_t v) { return v; }
Cell Real(double v) { return v; }
Cell OptReal(const std::optional<double>& v) { return v ? Cell(*v) : Cell(std::monostate{}); }

std::string NumberList(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) {
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof(buf), v[i]);
    if (i > 0) out += ',';
    out.append(buf, r.ptr);
  }
  return out + "]";
}

// The columns that say which run a row belongs to, looked up once per query.
class RunColumns {
 public:
  static StatusOr<RunColumns> Load(ResultReader& reader, const RunFilter& filter) {
    BTRL_ASSIGN_OR_RETURN(std::vector<RunInfo> runs, reader.Runs(filter));
    RunColumns c;
    for (RunInfo& r : runs) c.runs_.emplace(r.id, std::move(r));
    return c;
  }
  static std::vector<std::string> Names() {
    return {"run_id", "sweep_id", "task", "method", "num_contexts", "num_actions", "seed_index"};
  }
  std::vector<Cell> Of(int64_t run) const {
    const RunInfo& r = runs_.at(run);
    return {Int(r.id), Int(r.record.sweep_id), Text(r.record.task), Text(r.record.method),
            Int(r.record.num_contexts), Int(r.record.num_actions), Int(r.record.seed_index)};
  }

 private:
  std::map<int64_t, RunInfo> runs_;
};

// rows of run-keyed results: the run's columns, then the row's own.
template <typename Row, typename Fn>
ResultTable RunKeyed(const RunColumns& runs, const std::vector<std::string>& own,
                     const std::vector<Row>& rows, Fn cells) {
  ResultTable t;
  t.columns = RunColumns::Names();
  t.columns.insert(t.columns.end(), own.begin(), own.end());
  for (const Row& r : rows) {
    std::vector<Cell> row = runs.Of(r.run_id);
    for (Cell& c : cells(r)) row.push_back(std::move(c));
    t.rows.push_back(std::move(row));
  }
  return t;
}

StatusOr<ResultTable> Query(ResultReader& reader, const std::string& kind, const RunFilter& f) {
  ResultTable t;
  if (kind == "sweeps") {
    BTRL_ASSIGN_OR_RETURN(auto sweeps, reader.Sweeps(f));
    t.columns = {"sweep_id", "name", "runs", "runs_finished", "created_at", "finished_at"};
    for (const auto& s : sweeps) {
      t.rows.push_back({Int(s.id), Text(s.name), Int(s.runs), Int(s.runs_finished),
                        Text(s.created_at), Text(s.finished_at)});
    }
  } else if (kind == "runs") {
    BTRL_ASSIGN_OR_RETURN(auto runs, reader.Runs(f));
    t.columns = {"run_id", "sweep_id", "task", "method", "num_contexts", "num_actions",
                 "seed_index", "seed", "status", "attempts", "episodes", "last_checkpoint",
                 "started_at", "finished_at", "error"};
    for (const RunInfo& r : runs) {
      t.rows.push_back({Int(r.id), Int(r.record.sweep_id), Text(r.record.task), Text(r.record.method),
                        Int(r.record.num_contexts), Int(r.record.num_actions),
                        Int(r.record.seed_index), Int(r.record.seed), Text(r.status), Int(r.attempts),
                        Int(r.episodes),
                        r.last_checkpoint ? Int(*r.last_checkpoint) : Cell(std::monostate{}),
                        Text(r.started_at), Text(r.finished_at), Text(r.error)});
    }
  } else if (kind == "curves" || kind == "evals" || kind == "episodes") {
    BTRL_ASSIGN_OR_RETURN(RunColumns runs, RunColumns::Load(reader, f));
    if (kind == "curves") {
      BTRL_ASSIGN_OR_RETURN(auto rows, reader.Curves(f));
      t = RunKeyed(runs, {"episode", "mean_return", "collisions", "successes"}, rows,
                   [](const storage::RunCurvePoint& p) {
                     return std::vector<Cell>{Int(p.point.episode), Real(p.point.mean_return),
                                              Int(p.point.collisions), Int(p.point.successes)};
                   });
    } else if (kind == "evals") {
      BTRL_ASSIGN_OR_RETURN(auto rows, reader.Evaluations(f));
      t = RunKeyed(runs, {"context_idx", "context", "episode_return", "outcome", "steps"}, rows,
                   [](const storage::RunEvaluation& e) {
                     return std::vector<Cell>{Int(e.row.context_idx), Text(NumberList(e.row.context)),
                                              Real(e.row.episode_return), Text(e.row.outcome),
                                              Int(e.row.steps)};
                   });
    } else {
      BTRL_ASSIGN_OR_RETURN(auto rows, reader.Episodes(f));
      t = RunKeyed(runs, {"episode", "context_idx", "episode_return", "outcome", "steps",
                          "transitions", "worker", "wall_ms"},
                   rows, [](const storage::RunEpisode& e) {
                     return std::vector<Cell>{Int(e.row.episode), Int(e.row.context_idx),
                                              Real(e.row.episode_return), Text(e.row.outcome),
                                              Int(e.row.steps), Int(e.row.transitions),
                                              Text(e.row.worker), Real(e.row.wall_ms)};
                   });
    }
  } else if (kind == "aggregates") {
    BTRL_ASSIGN_OR_RETURN(auto rows, reader.Aggregates(f));
    t.columns = {"sweep_id", "task", "method", "num_contexts", "num_actions", "n_seeds",
                 "mean_return", "std_return", "mean_collisions", "std_collisions"};
    for (const auto& a : rows) {
      t.rows.push_back({Int(a.sweep_id), Text(a.task), Text(a.method), Int(a.num_contexts),
                        Int(a.num_actions), Int(a.n_seeds), Real(a.mean_return), OptReal(a.std_return),
                        Real(a.mean_collisions), OptReal(a.std_collisions)});
    }
  } else if (kind == "curve-aggregates") {
    BTRL_ASSIGN_OR_RETURN(auto rows, reader.CurveAggregates(f));
    t.columns = {"sweep_id", "task", "method", "num_contexts", "num_actions", "episode", "n_seeds",
                 "mean_return", "std_return", "mean_collisions", "mean_successes"};
    for (const auto& a : rows) {
      t.rows.push_back({Int(a.sweep_id), Text(a.task), Text(a.method), Int(a.num_contexts),
                        Int(a.num_actions), Int(a.episode), Int(a.n_seeds), Real(a.mean_return),
                        OptReal(a.std_return), Real(a.mean_collisions), Real(a.mean_successes)});
    }
  } else {
    return InvalidArgumentError("unknown query '" + kind + "'");
  }
  return t;
}

int Print(const ResultTable& t, storage::TableFormat format) {
  std::fputs(storage::FormatTable(t, format).c_str(), stdout);
  std::fflush(stdout);
  return 0;
}

}  // namespace

int FailWith(const std::string& command, const Status& s) {
  const bool bad_input = s.code() == StatusCode::kInvalidArgument || s.code() == StatusCode::kNotFound ||
                         s.code() == StatusCode::kAlreadyExists;
  return Fail(command, s.message(), bad_input ? 2 : 1);
}

int QueryCommand(const std::vector<std::string>& args) {
  std::string db = "btrl.db", format = "table", task, method;
  int64_t sweep = 0, run = 0;
  int contexts = 0, k = 0, seed = 0;
  Flags f("query", std::string("query <") + kKinds + "> [flags]");
  f.String("db", &db, "the results database (read-only; never created)");
  f.Int64("sweep", &sweep, "only this sweep id");
  f.String("task", &task, "only this task (obstacle2d, obstacle2d-forbidden)");
  f.String("method", &method, "only this method (bt-sac, bt-sac-episode, sac, bt-bo)");
  f.Int("contexts", &contexts, "only runs with this many training contexts");
  f.Int("K", &k, "only runs with this many parameterised actions");
  f.Int("seed", &seed, "only this seed index");
  f.Int64("run", &run, "only this run id");
  f.String("format", &format, "table | csv | json | markdown");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (f.positional().size() != 1) {
    return Fail("query", std::string("say what to query: ") + kKinds, 2);
  }
  const std::string kind = f.positional()[0];
  const std::vector<std::string> kinds = {"sweeps",   "config",     "runs",
                                          "curves",   "evals",      "episodes",
                                          "aggregates", "curve-aggregates"};
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    return Fail("query", "unknown query '" + kind + "' (" + kKinds + ")", 2);
  }
  auto fmt = storage::ParseTableFormat(format);
  if (!fmt.ok()) return FailWith("query", fmt.status());
  RunFilter filter;
  if (f.Given("sweep")) filter.sweep = sweep;
  if (f.Given("task")) filter.task = task;
  if (f.Given("method")) filter.method = method;
  if (f.Given("contexts")) filter.num_contexts = contexts;
  if (f.Given("K")) filter.num_actions = k;
  if (f.Given("seed")) filter.seed_index = seed;
  if (f.Given("run")) filter.run = run;
  if ((kind == "aggregates" || kind == "curve-aggregates") && (filter.seed_index || filter.run)) {
    return Fail("query", kind + " are over seeds: --seed and --run do not apply", 2);
  }
  if (kind == "config" && !filter.sweep) return Fail("query", "config needs --sweep N", 2);

  auto reader = ResultReader::Open(db);
  if (!reader.ok()) return FailWith("query", reader.status());
  if (kind == "config") {
    auto sweeps = (*reader)->Sweeps({.sweep = filter.sweep});
    if (!sweeps.ok()) return FailWith("query", sweeps.status());
    // As launched: without the commit stamp the scheduler put before it (core/common/commit_stamp.h).
    const std::string_view text = WithoutCommitStamp(sweeps->front().config_text);
    std::fwrite(text.data(), 1, text.size(), stdout);
    std::fflush(stdout);
    return 0;
  }
  auto table = Query(**reader, kind, filter);
  if (!table.ok()) return FailWith("query", table.status());
  return Print(*table, *fmt);
}

int SqlCommand(const std::vector<std::string>& args) {
  std::string db = "btrl.db", format = "table";
  Flags f("sql", "sql [flags] \"SELECT ...\"   (one read-only statement)");
  f.String("db", &db, "the results database (opened read-only)");
  f.String("format", &format, "table | csv | json | markdown");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (f.positional().size() != 1) return Fail("sql", "give one SQL statement (quote it)", 2);
  auto fmt = storage::ParseTableFormat(format);
  if (!fmt.ok()) return FailWith("sql", fmt.status());
  auto reader = ResultReader::Open(db);
  if (!reader.ok()) return FailWith("sql", reader.status());
  auto table = (*reader)->Sql(f.positional()[0]);
  if (!table.ok()) return FailWith("sql", table.status());
  return Print(*table, *fmt);
}

}  // namespace btrl::cli
