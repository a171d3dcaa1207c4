#include "storage/result_reader.h"

#include <filesystem>
#include <system_error>
#include <variant>

#include "storage/internal/json.h"
#include "storage/internal/migrate.h"
#include "storage/internal/run_queries.h"
#include "storage/internal/sqlite.h"
#include "storage/schema.h"

namespace btrl::storage {

using internal::Connection;
using internal::Statement;

namespace {

// A WHERE clause built from a RunFilter, with its arguments bound as ?1, ?2, ...
struct Where {
  std::string sql;  // "" or " WHERE a = ?1 AND b = ?2"
  std::vector<std::variant<int64_t, std::string>> args;

  void Add(const std::string& column, std::variant<int64_t, std::string> v) {
    sql += (args.empty() ? " WHERE " : " AND ") + column + " = ?" + std::to_string(args.size() + 1);
    args.push_back(std::move(v));
  }
  void BindTo(Statement& st) const {
    for (size_t i = 0; i < args.size(); ++i) {
      const int idx = static_cast<int>(i + 1);
      if (const auto* n = std::get_if<int64_t>(&args[i])) {
        st.Bind(idx, *n);
      } else {
        st.BindText(idx, std::get<std::string>(args[i]));
      }
    }
  }
};

// `prefix` qualifies the column names ("r." for the runs table).
Where RunWhere(const RunFilter& f, const std::string& prefix) {
  Where w;
  if (f.sweep) w.Add(prefix + "sweep_id", *f.sweep);
  if (f.task) w.Add(prefix + "task", *f.task);
  if (f.method) w.Add(prefix + "method", *f.method);
  if (f.num_contexts) w.Add(prefix + "num_contexts", int64_t{*f.num_contexts});
  if (f.num_actions) w.Add(prefix + "num_actions", int64_t{*f.num_actions});
  if (f.seed_index) w.Add(prefix + "seed_index", int64_t{*f.seed_index});
  if (f.run) w.Add(prefix + "id", *f.run);
  return w;
}

std::optional<double> OptionalReal(const Statement& st, int col) {
  if (st.IsNull(col)) return std::nullopt;
  return st.Double(col);
}

Cell ColumnCell(const Statement& st, int col) {
  switch (st.ColumnType(col)) {
    case SQLITE_INTEGER: return st.Int(col);
    case SQLITE_FLOAT: return st.Double(col);
    case SQLITE_TEXT: return st.Text(col);
    case SQLITE_BLOB: return BlobCell{std::string(st.Blob(col))};
    default: return std::monostate{};
  }
}

// Runs `sql` with `where` bound and calls row(st) for each row.
template <typename Fn>
Status ForEachRow(Connection& conn, const std::string& sql, const Where& where, Fn&& row) {
  BTRL_ASSIGN_OR_RETURN(Statement st, conn.Cached(sql));
  where.BindTo(st);
  return internal::ForEachRow(st, std::forward<Fn>(row));
}

Status RefuseSeedFilters(const RunFilter& f) {
  if (f.seed_index || f.run) {
    return InvalidArgumentError("aggregates are over seeds: a seed index or run filter does not apply");
  }
  return Status::Ok();
}

}  // namespace

ResultReader::ResultReader(std::string path, std::unique_ptr<Connection> conn)
    : path_(std::move(path)), conn_(std::move(conn)) {}

ResultReader::~ResultReader() = default;

StatusOr<std::unique_ptr<ResultReader>> ResultReader::Open(const std::string& path,
                                                           const ReaderOptions& options) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFoundError(path + " does not exist");
  BTRL_ASSIGN_OR_RETURN(std::unique_ptr<Connection> conn, Connection::Open(path, SQLITE_OPEN_READONLY));
  sqlite3_busy_timeout(conn->get(), options.busy_timeout_ms);
  sqlite3_limit(conn->get(), SQLITE_LIMIT_ATTACHED, 0);
  BTRL_ASSIGN_OR_RETURN(internal::SchemaState state, internal::InspectSchema(*conn));
  BTRL_RETURN_IF_ERROR(internal::CheckReadable(state, path, kSchemaVersion));
  return std::unique_ptr<ResultReader>(new ResultReader(path, std::move(conn)));
}

template <typename T, typename Fn>
StatusOr<std::vector<T>> ResultReader::Select(const RunFilter& f, const std::string& prefix,
                                              const std::string& select, const std::string& order,
                                              Fn&& row) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_RETURN_IF_ERROR(CheckFilterIds(f));
  const Where where = RunWhere(f, prefix);
  std::vector<T> out;
  BTRL_RETURN_IF_ERROR(ForEachRow(*conn_, select + where.sql + " ORDER BY " + order, where,
                                  [&](const Statement& st) -> Status {
                                    BTRL_ASSIGN_OR_RETURN(T value, row(st));
                                    out.push_back(std::move(value));
                                    return Status::Ok();
                                  }));
  return out;
}

Status ResultReader::CheckFilterIds(const RunFilter& f) {
  if (f.run) BTRL_RETURN_IF_ERROR(internal::RunStatus(*conn_, *f.run).status());
  if (f.sweep) {
    BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached("SELECT 1 FROM sweeps WHERE id = ?1"));
    BTRL_ASSIGN_OR_RETURN(bool found, st.Bind(1, *f.sweep).Step());
    if (!found) return NotFoundError("sweep " + std::to_string(*f.sweep) + " does not exist");
  }
  return Status::Ok();
}

StatusOr<std::vector<SweepInfo>> ResultReader::Sweeps(const RunFilter& f) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_RETURN_IF_ERROR(CheckFilterIds(f));
  std::string sql =
      "SELECT s.id, s.name, s.config_text, s.created_at, s.finished_at, "
      "(SELECT count(*) FROM runs r WHERE r.sweep_id = s.id), "
      "(SELECT count(*) FROM runs r WHERE r.sweep_id = s.id AND r.status = 'finished'), s.stopped_at "
      "FROM sweeps s";
  const Where runs = RunWhere(f, "r.");
  if (!runs.args.empty()) sql += " WHERE s.id IN (SELECT r.sweep_id FROM runs r" + runs.sql + ")";
  std::vector<SweepInfo> out;
  BTRL_RETURN_IF_ERROR(ForEachRow(*conn_, sql + " ORDER BY s.id", runs, [&](const Statement& st) {
    SweepInfo s{st.Int(0), st.Text(1), st.Text(2), st.Text(3), st.Text(4), st.Text(7)};
    s.runs = static_cast<int>(st.Int(5));
    s.runs_finished = static_cast<int>(st.Int(6));
    out.push_back(std::move(s));
    return Status::Ok();
  }));
  return out;
}

StatusOr<std::vector<RunInfo>> ResultReader::Runs(const RunFilter& f) {
  return Select<RunInfo>(
      f, "r.",
      "SELECT r.id, r.sweep_id, r.task, r.method, r.num_contexts, r.num_actions, r.seed_index, "
      "r.seed, r.seeds_json, r.status, r.attempts, r.error, r.created_at, r.started_at, "
      "r.finished_at, (SELECT count(*) FROM episodes e WHERE e.run_id = r.id), "
      "(SELECT max(episode) FROM checkpoints c WHERE c.run_id = r.id) FROM runs r",
      "r.sweep_id, r.task, r.method, r.num_contexts, r.num_actions, r.seed_index",
      [](const Statement& st) -> StatusOr<RunInfo> {
        RunInfo r;
        r.id = st.Int(0);
        r.record = {st.Int(1), st.Text(2), st.Text(3), static_cast<int>(st.Int(4)),
                    static_cast<int>(st.Int(5)), static_cast<int>(st.Int(6)), st.Int(7), st.Text(8)};
        r.status = st.Text(9);
        r.attempts = static_cast<int>(st.Int(10));
        r.error = st.Text(11);
        r.created_at = st.Text(12);
        r.started_at = st.Text(13);
        r.finished_at = st.Text(14);
        r.episodes = static_cast<int>(st.Int(15));
        if (!st.IsNull(16)) r.last_checkpoint = static_cast<int>(st.Int(16));
        return r;
      });
}

StatusOr<std::vector<RunCurvePoint>> ResultReader::Curves(const RunFilter& f) {
  return Select<RunCurvePoint>(
      f, "r.",
      "SELECT c.run_id, c.episode, c.mean_return, c.collisions, c.successes FROM curve c "
      "JOIN runs r ON r.id = c.run_id",
      "c.run_id, c.episode", [](const Statement& st) -> StatusOr<RunCurvePoint> {
        return RunCurvePoint{st.Int(0), {static_cast<int>(st.Int(1)), st.Double(2),
                                         static_cast<int>(st.Int(3)), static_cast<int>(st.Int(4))}};
      });
}

StatusOr<std::vector<RunEvaluation>> ResultReader::Evaluations(const RunFilter& f) {
  return Select<RunEvaluation>(
      f, "r.",
      "SELECT e.run_id, e.context_idx, e.context_json, e.episode_return, e.outcome, e.steps "
      "FROM evaluations e JOIN runs r ON r.id = e.run_id",
      "e.run_id, e.context_idx", [](const Statement& st) -> StatusOr<RunEvaluation> {
        RunEvaluation e;
        e.run_id = st.Int(0);
        e.row.context_idx = static_cast<int>(st.Int(1));
        BTRL_ASSIGN_OR_RETURN(e.row.context, internal::ParseNumberListJson(st.Text(2)));
        e.row.episode_return = st.Double(3);
        e.row.outcome = st.Text(4);
        e.row.steps = static_cast<int>(st.Int(5));
        return e;
      });
}

StatusOr<std::vector<RunEpisode>> ResultReader::Episodes(const RunFilter& f) {
  return Select<RunEpisode>(
      f, "r.",
      "SELECT e.run_id, e.episode, e.context_idx, e.episode_return, e.outcome, e.steps, "
      "e.transitions, e.worker, e.wall_ms FROM episodes e JOIN runs r ON r.id = e.run_id",
      "e.run_id, e.episode", [](const Statement& st) -> StatusOr<RunEpisode> {
        return RunEpisode{st.Int(0),
                          {static_cast<int>(st.Int(1)), static_cast<int>(st.Int(2)), st.Double(3),
                           st.Text(4), static_cast<int>(st.Int(5)), static_cast<int>(st.Int(6)),
                           st.Text(7), st.Double(8)}};
      });
}

StatusOr<std::vector<ValidationAggregate>> ResultReader::Aggregates(const RunFilter& f) {
  BTRL_RETURN_IF_ERROR(RefuseSeedFilters(f));
  return Select<ValidationAggregate>(
      f, "",
      "SELECT sweep_id, task, method, num_contexts, num_actions, n_seeds, mean_return, "
      "std_return, mean_collisions, std_collisions FROM validation_aggregates",
      "sweep_id, task, method, num_contexts, num_actions",
      [](const Statement& st) -> StatusOr<ValidationAggregate> {
        return ValidationAggregate{st.Int(0), st.Text(1), st.Text(2), static_cast<int>(st.Int(3)),
                                   static_cast<int>(st.Int(4)), static_cast<int>(st.Int(5)),
                                   st.Double(6), OptionalReal(st, 7), st.Double(8), OptionalReal(st, 9)};
      });
}

StatusOr<std::vector<CurveAggregate>> ResultReader::CurveAggregates(const RunFilter& f) {
  BTRL_RETURN_IF_ERROR(RefuseSeedFilters(f));
  return Select<CurveAggregate>(
      f, "",
      "SELECT sweep_id, task, method, num_contexts, num_actions, episode, n_seeds, mean_return, "
      "std_return, mean_collisions, mean_successes FROM curve_aggregates",
      "sweep_id, task, method, num_contexts, num_actions, episode",
      [](const Statement& st) -> StatusOr<CurveAggregate> {
        return CurveAggregate{st.Int(0), st.Text(1), st.Text(2), static_cast<int>(st.Int(3)),
                              static_cast<int>(st.Int(4)), static_cast<int>(st.Int(5)),
                              static_cast<int>(st.Int(6)), st.Double(7), OptionalReal(st, 8),
                              st.Double(9), st.Double(10)};
      });
}

StatusOr<std::vector<std::vector<double>>> ResultReader::Contexts(int64_t run, ContextSetKind kind) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_RETURN_IF_ERROR(internal::RunStatus(*conn_, run).status());
  Where where;
  where.Add("run_id", run);
  where.Add("kind", std::string(ContextSetKindName(kind)));
  std::vector<std::vector<double>> out;
  BTRL_RETURN_IF_ERROR(ForEachRow(*conn_, "SELECT values_json FROM contexts" + where.sql + " ORDER BY idx",
                                  where, [&](const Statement& st) -> Status {
                                    BTRL_ASSIGN_OR_RETURN(auto v, internal::ParseNumberListJson(st.Text(0)));
                                    out.push_back(std::move(v));
                                    return Status::Ok();
                                  }));
  return out;
}

StatusOr<std::optional<StoredCheckpoint>> ResultReader::LatestCheckpoint(int64_t run) {
  std::lock_guard<std::mutex> lock(mu_);
  return internal::LatestVerifiedCheckpoint(*conn_, run);
}

StatusOr<std::string> ResultReader::ReadReplayRows(int64_t run, int64_t from_row, int64_t to_row) {
  std::lock_guard<std::mutex> lock(mu_);
  return internal::ReadReplayRows(*conn_, run, from_row, to_row);
}

StatusOr<ResultTable> ResultReader::Sql(const std::string& sql) {
  std::lock_guard<std::mutex> lock(mu_);
  std::string_view tail;
  auto prepared = conn_->Prepare(sql, &tail);
  if (!prepared.ok()) {
    // A syntax error or an unknown table is the caller's input, not our failure.
    if (prepared.status().code() == StatusCode::kInternal) {
      return InvalidArgumentError("SQL: " + prepared.status().message());
    }
    return prepared.status();
  }
  Statement st = std::move(prepared).value();
  if (auto next = conn_->Prepare(tail); next.ok() || next.status().code() != StatusCode::kInvalidArgument) {
    return InvalidArgumentError("one SQL statement at a time, please");
  }
  if (!sqlite3_stmt_readonly(st.get())) {
    return InvalidArgumentError("only read-only statements are allowed (this one would write): " + sql);
  }
  ResultTable t;
  for (int c = 0; c < st.ColumnCount(); ++c) t.columns.push_back(st.ColumnName(c));
  while (true) {
    BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
    if (!row) break;
    std::vector<Cell> cells;
    for (int c = 0; c < st.ColumnCount(); ++c) cells.push_back(ColumnCell(st, c));
    t.rows.push_back(std::move(cells));
  }
  return t;
}

}  // namespace btrl::storage
