// ResultReader: typed, filtered queries over a results database (storage/schema.h) and a
// read-only ad-hoc SQL runner, for `btrl query`, `btrl sql`, reports and tests.
//
// The connection is opened SQLITE_OPEN_READONLY (the file is never created or changed, ATTACH is
// disabled) and, the database being in WAL mode, reads a consistent snapshot per query while a
// ResultStore writes: it never blocks the writer and is never blocked by it.
//
// Errors: kNotFound for a missing file or an unknown sweep / run id named in a filter ("run 42
// does not exist"); kFailedPrecondition for a database of another schema version ("... run
// `btrl db migrate`") or one that is not a btrl database; kDataLoss for a file that is not an
// SQLite database or is corrupt; kInvalidArgument for SQL that is not one read-only statement.
//
// Thread safety: every method is safe to call from several threads (an internal mutex
// serializes them).
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/common/status.h"
#include "storage/result_table.h"
#include "storage/rows.h"

namespace btrl::storage {

namespace internal {
class Connection;
}  // namespace internal

struct ReaderOptions {
  // How long a query waits when the database is locked (only while a writer recovers a WAL).
  int busy_timeout_ms = 5000;
};

// Restricts a query to the runs matching every field that is set.
struct RunFilter {
  std::optional<int64_t> sweep;
  std::optional<std::string> task;
  std::optional<std::string> method;
  std::optional<int> num_contexts;
  std::optional<int> num_actions;  // K
  std::optional<int> seed_index;
  std::optional<int64_t> run;
};

struct SweepInfo {
  int64_t id = 0;
  std::string name;
  std::string config_text;  // verbatim
  std::string created_at;
  std::string finished_at;  // empty while running
  std::string stopped_at;   // empty unless `btrl sweep stop` stopped it
  int runs = 0;             // runs in the sweep
  int runs_finished = 0;
};

struct RunInfo {
  int64_t id = 0;
  RunRecord record;
  std::string status;  // pending | running | finished | failed
  int attempts = 0;
  std::string error;   // empty unless failed
  std::string created_at, started_at, finished_at;  // empty when not (yet) set
  int episodes = 0;                  // episode rows stored
  std::optional<int> last_checkpoint;  // episode of the newest checkpoint
};

struct RunCurvePoint {
  int64_t run_id = 0;
  CurveRow point;
};

struct RunEvaluation {
  int64_t run_id = 0;
  EvaluationRow row;
};

struct RunEpisode {
  int64_t run_id = 0;
  EpisodeRow row;
};

// A row of the validation_aggregates view (the paper's Table 1). Standard deviations are the
// sample std over seeds (n - 1), absent for a single seed.
struct ValidationAggregate {
  int64_t sweep_id = 0;
  std::string task, method;
  int num_contexts = 0, num_actions = 0;
  int n_seeds = 0;
  double mean_return = 0;
  std::optional<double> std_return;
  double mean_collisions = 0;
  std::optional<double> std_collisions;
};

// A row of the curve_aggregates view (the paper's Fig. 4).
struct CurveAggregate {
  int64_t sweep_id = 0;
  std::string task, method;
  int num_contexts = 0, num_actions = 0;
  int episode = 0;
  int n_seeds = 0;
  double mean_return = 0;
  std::optional<double> std_return;
  double mean_collisions = 0;
  double mean_successes = 0;
};

class ResultReader {
 public:
  // Refuses a missing file (without creating it), a non-btrl or corrupt file, and a schema
  // version other than kSchemaVersion, changing nothing.
  static StatusOr<std::unique_ptr<ResultReader>> Open(const std::string& path,
                                                      const ReaderOptions& options = {});
  ~ResultReader();

  const std::string& path() const { return path_; }

  // Sweeps by id; with run fields set in the filter, only sweeps having a matching run.
  StatusOr<std::vector<SweepInfo>> Sweeps(const RunFilter& filter = {});
  // Ordered by sweep, task, method, contexts, K, seed index.
  StatusOr<std::vector<RunInfo>> Runs(const RunFilter& filter = {});
  // Ordered by run, then episode / context index.
  StatusOr<std::vector<RunCurvePoint>> Curves(const RunFilter& filter = {});
  StatusOr<std::vector<RunEvaluation>> Evaluations(const RunFilter& filter = {});
  StatusOr<std::vector<RunEpisode>> Episodes(const RunFilter& filter = {});
  // The aggregate views; seed_index and run filters are refused (they aggregate over seeds).
  StatusOr<std::vector<ValidationAggregate>> Aggregates(const RunFilter& filter = {});
  StatusOr<std::vector<CurveAggregate>> CurveAggregates(const RunFilter& filter = {});

  // A run's context set, in index order.
  StatusOr<std::vector<std::vector<double>>> Contexts(int64_t run, ContextSetKind kind);
  // As ResultStore::LatestCheckpoint / ReadReplayRows, from this read-only connection.
  StatusOr<std::optional<StoredCheckpoint>> LatestCheckpoint(int64_t run);
  StatusOr<std::string> ReadReplayRows(int64_t run, int64_t from_row, int64_t to_row);

  // Runs one read-only SQL statement and returns its columns and rows. Refuses (kInvalidArgument)
  // more than one statement and any statement that would write (sqlite3_stmt_readonly).
  StatusOr<ResultTable> Sql(const std::string& sql);

 private:
  ResultReader(std::string path, std::unique_ptr<internal::Connection> conn);
  // kNotFound when the filter names a sweep or run that does not exist.
  Status CheckFilterIds(const RunFilter& filter);
  // Runs `select` + the filter's WHERE (columns qualified by `prefix`) + ORDER BY `order`,
  // converting each row with row(st) -> StatusOr<T>.
  template <typename T, typename Fn>
  StatusOr<std::vector<T>> Select(const RunFilter& filter, const std::string& prefix,
                                  const std::string& select, const std::string& order, Fn&& row);

  std::string path_;
  std::mutex mu_;
  std::unique_ptr<internal::Connection> conn_;
};

}  // namespace btrl::storage
