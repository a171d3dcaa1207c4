// ResultStore: the single writer of a results database (storage/schema.h) — sweeps, runs, their
// context sets, training episodes, learning curves, final evaluations, checkpoints with the
// replay log, and workers.
//
// Durability: WAL journal with synchronous=FULL, so a committed call survives a crash of this
// process and of the machine; a killed writer loses only what it had not committed. Every
// multi-row write is one transaction: a checkpoint with its episodes, curve points and replay rows
// is in the database entirely or not at all, and the previous checkpoint stays intact until the
// new one commits. Readers (ResultReader, the sqlite3 shell, pandas) read concurrently from their
// own read-only connections and never block this writer.
//
// Several writer processes on one file are correct (SQLite serializes them; each transaction
// takes the write lock up front, waiting up to busy_timeout_ms) but one writer per database is
// the intended use.
//
// Errors: kInvalidArgument for malformed input (nothing is written), kNotFound for an unknown
// sweep or run id, kFailedPrecondition for a write that contradicts what is stored (other seeds
// for an existing run, other context values, a checkpoint that does not continue the last one),
// kDataLoss for a corrupt file, kUnavailable when the lock could not be had in time.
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
#include "storage/rows.h"

namespace btrl::storage {

namespace internal {
class Connection;
}  // namespace internal

struct OpenOptions {
  // Create the file (and the schema) when it does not exist; else kNotFound.
  bool create_if_missing = true;
  // How long a write waits for another connection's write lock before kUnavailable.
  int busy_timeout_ms = 5000;
  // The SQLite VFS to use (empty: the default). Tests register a fault-injecting VFS.
  std::string vfs;
};

class ResultStore {
 public:
  // Opens (creating if allowed) and migrates the database forward to kSchemaVersion, copying an
  // existing non-empty database to "<path>.v<old version>.bak" first. Refuses, changing nothing:
  // a file that is not a btrl database or is corrupt (kDataLoss / kFailedPrecondition), and a
  // schema version newer than this code's (kFailedPrecondition, "schema version 2 is newer than
  // this btrl (1)").
  static StatusOr<std::unique_ptr<ResultStore>> Open(const std::string& path,
                                                     const OpenOptions& options = {});
  ~ResultStore();

  const std::string& path() const { return path_; }
  // The schema version the file had before Open, and the backup taken (empty if none).
  int opened_from_version() const { return opened_from_version_; }
  const std::string& migration_backup() const { return migration_backup_; }

  // A new sweep; config_text is stored verbatim.
  StatusOr<int64_t> CreateSweep(const std::string& name, const std::string& config_text);
  // Sets sweeps.finished_at.
  Status FinishSweep(int64_t sweep);
  // Records `btrl sweep stop` (stopped) or `resume` (not stopped); NotFound for an unknown sweep.
  Status SetSweepStopped(int64_t sweep, bool stopped);

  // The run with r's key (sweep, task, method, contexts, K, seed index), created as 'pending' if
  // new. An existing run must have the same seed and seeds_json (kFailedPrecondition otherwise).
  StatusOr<int64_t> FindOrCreateRun(const RunRecord& r);
  // Stores a context set of a run. Idempotent: storing the same values again is OK; different
  // values (or another count) for a stored set are refused, so a resumed run cannot silently
  // train on other contexts.
  Status SetContexts(int64_t run, ContextSetKind kind, const std::vector<std::vector<double>>& values);
  // The run's status: "pending", "running", "finished" or "failed" (kNotFound for an unknown id).
  StatusOr<std::string> RunStatus(int64_t run);
  // status 'running', attempts + 1, started_at = now, error cleared. Refuses a finished run.
  Status MarkRunStarted(int64_t run);
  // status 'failed', error, finished_at = now.
  Status MarkRunFailed(int64_t run, const std::string& error);

  // One transaction: w.episodes, w.curve, the replay chunk and the checkpoint row (see
  // CheckpointWrite in rows.h for what they must cover). After the commit, in a second
  // transaction, checkpoints older than the newest two are deleted and so are the replay chunks
  // neither of the kept ones still needs. Refuses (kInvalidArgument / kFailedPrecondition,
  // nothing written) a checkpoint that is not newer than the stored ones, episode or curve rows
  // outside the checkpoint's range or already stored, and replay rows that leave a gap or overlap.
  Status CommitCheckpoint(int64_t run, const CheckpointWrite& w);

  // The newest checkpoint whose state passes its CRC-32C and whose live replay rows are all in
  // the replay log; a newest one that fails falls back to the previous one, with a warning in the
  // log. nullopt when there is none. For a finished run (its replay log is gone) only the state
  // is verified: the checkpoint holds the final policy, not something to resume.
  StatusOr<std::optional<StoredCheckpoint>> LatestCheckpoint(int64_t run);
  // Replay rows [from_row, to_row) of a run, concatenated, each chunk verified against its
  // CRC-32C (kDataLoss on a mismatch or a missing row).
  StatusOr<std::string> ReadReplayRows(int64_t run, int64_t from_row, int64_t to_row);

  // Rolls a run back to its checkpoint at `first_episode` before the work after it is redone:
  // deletes the episode rows >= first_episode, the curve points > first_episode (the one at
  // first_episode belongs to that checkpoint), the checkpoints newer than it and the replay rows
  // they added. first_episode = 0 with no checkpoint at 0 rolls back to the start (all episodes,
  // curve points, checkpoints and replay rows). Rows are only ever written with a checkpoint, so
  // after resuming from the newest checkpoint there is nothing to delete; this matters when the
  // newest one was corrupt and LatestCheckpoint fell back to an older one. kFailedPrecondition if
  // first_episode > 0 is not a checkpoint of the run.
  Status DiscardAfter(int64_t run, int first_episode);

  // One transaction: the evaluation rows, status 'finished', finished_at = now, and the run's
  // replay log deleted (a finished run is never resumed; its checkpoints, with the final policy,
  // are kept). Refuses a run that is already finished.
  Status FinishRun(int64_t run, const std::vector<EvaluationRow>& eval);

  // Inserts or refreshes a worker (first_seen kept, last_seen = now).
  Status RecordWorker(const std::string& name, const std::string& host, int64_t pid);

 private:
  ResultStore(std::string path, std::unique_ptr<internal::Connection> conn);
  // The unlocked versions for use inside a locked method.
  StatusOr<std::string> RunStatusLocked(int64_t run);
  Status PruneCheckpoints(int64_t run);

  std::string path_;
  std::mutex mu_;
  std::unique_ptr<internal::Connection> conn_;
  int opened_from_version_ = 0;
  std::string migration_backup_;
};

}  // namespace btrl::storage
