#include "storage/result_store.h"

#include <cmath>
#include <filesystem>
#include <set>
#include <system_error>

#include "storage/crc32c.h"
#include "storage/internal/json.h"
#include "storage/internal/migrate.h"
#include "storage/internal/run_queries.h"
#include "storage/internal/sqlite.h"
#include "storage/schema.h"

namespace btrl::storage {

using internal::Connection;
using internal::Statement;
using internal::Transaction;

namespace {

constexpr const char* kNow = "strftime('%Y-%m-%dT%H:%M:%fZ', 'now')";

std::string RunName(int64_t run) { return "run " + std::to_string(run); }

// Constraint failures become messages about the row, not the SQL.
Status Describe(Status s, const std::string& what) {
  if (s.ok()) return s;
  if (s.code() == StatusCode::kFailedPrecondition &&
      s.message().find("UNIQUE constraint failed") != std::string::npos) {
    return FailedPreconditionError(what + " is already stored");
  }
  return s.WithContext(what);
}

Status ValidateCheckpoint(int64_t run, const CheckpointWrite& w) {
  const std::string at = RunName(run) + " checkpoint at episode " + std::to_string(w.episode);
  auto bad = [&](const std::string& m) { return InvalidArgumentError(at + ": " + m); };
  if (w.episode < 0) return bad("the episode is negative");
  if (w.state.empty()) return bad("the state is empty");
  if (w.replay_capacity < 1) return bad("replay_capacity must be >= 1");
  if (w.replay_first_row < 0 || w.replay_num_rows < 0) return bad("negative replay rows");
  if (w.replay_first_row + w.replay_num_rows != w.replay_total_rows) {
    return bad("replay rows [" + std::to_string(w.replay_first_row) + ", " +
               std::to_string(w.replay_first_row + w.replay_num_rows) + ") do not end at " +
               "replay_total_rows " + std::to_string(w.replay_total_rows));
  }
  if (w.replay_num_rows == 0 ? !w.replay_data.empty()
                             : w.replay_data.empty() || w.replay_data.size() % w.replay_num_rows != 0) {
    return bad(std::to_string(w.replay_data.size()) + " bytes of replay data are not " +
               std::to_string(w.replay_num_rows) + " equal rows");
  }
  std::set<int> seen;
  for (const EpisodeRow& e : w.episodes) {
    const std::string ep = "episode " + std::to_string(e.episode);
    if (e.episode < 0 || e.episode >= w.episode) return bad(ep + " is not before the checkpoint");
    if (!seen.insert(e.episode).second) return bad(ep + " appears twice");
    if (!std::isfinite(e.episode_return) || !std::isfinite(e.wall_ms)) return bad(ep + ": not finite");
    if (e.outcome.empty()) return bad(ep + ": empty outcome");
  }
  seen.clear();
  for (const CurveRow& c : w.curve) {
    const std::string pt = "curve point at episode " + std::to_string(c.episode);
    if (c.episode < 0 || c.episode > w.episode) return bad(pt + " is after the checkpoint");
    if (!seen.insert(c.episode).second) return bad(pt + " appears twice");
    if (!std::isfinite(c.mean_return)) return bad(pt + ": mean_return is not finite");
  }
  return Status::Ok();
}

}  // namespace

ResultStore::ResultStore(std::string path, std::unique_ptr<Connection> conn)
    : path_(std::move(path)), conn_(std::move(conn)) {}

ResultStore::~ResultStore() = default;

StatusOr<std::unique_ptr<ResultStore>> ResultStore::Open(const std::string& path,
                                                         const OpenOptions& options) {
  std::error_code ec;
  if (!options.create_if_missing && !std::filesystem::exists(path, ec)) {
    return NotFoundError(path + " does not exist");
  }
  const int flags = SQLITE_OPEN_READWRITE | (options.create_if_missing ? SQLITE_OPEN_CREATE : 0);
  BTRL_ASSIGN_OR_RETURN(std::unique_ptr<Connection> conn,
                        Connection::Open(path, flags, options.vfs.empty() ? nullptr : options.vfs.c_str()));
  sqlite3_busy_timeout(conn->get(), options.busy_timeout_ms);
  // Nothing above wrote to the file; every refusal must happen before the first write below.
  BTRL_ASSIGN_OR_RETURN(internal::SchemaState state, internal::InspectSchema(*conn));
  BTRL_RETURN_IF_ERROR(internal::CheckWritable(state, path, kSchemaVersion));

  // Migrations first, so the backup is of the file exactly as it was.
  BTRL_ASSIGN_OR_RETURN(internal::MigrationReport m,
                        internal::MigrateForward(*conn, state, Migrations()));
  if (!m.backup_path.empty()) {
    BTRL_LOG(INFO) << path << ": migrated schema " << m.from_version << " -> " << m.to_version
                   << " (backup: " << m.backup_path << ")";
  }
  BTRL_ASSIGN_OR_RETURN(std::string mode, conn->QueryText("PRAGMA journal_mode = WAL"));
  if (mode != "wal") return InternalError(path + ": could not switch to WAL (journal_mode " + mode + ")");
  // FULL: the WAL is synced at every commit, so a committed checkpoint also survives a power cut
  // (NORMAL survives a process crash only). Commits are few (one per checkpoint), so the fsync is
  // cheap. A WAL that grew past 16 MB (a full replay chunk) is truncated back when it restarts,
  // instead of keeping its high-water size on disk.
  BTRL_RETURN_IF_ERROR(conn->Exec("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON; "
                                  "PRAGMA journal_size_limit = 16777216"));
  std::unique_ptr<ResultStore> store(new ResultStore(path, std::move(conn)));
  store->opened_from_version_ = m.from_version;
  store->migration_backup_ = m.backup_path;
  return store;
}

StatusOr<std::string> ResultStore::RunStatusLocked(int64_t run) { return internal::RunStatus(*conn_, run); }

StatusOr<std::string> ResultStore::RunStatus(int64_t run) {
  std::lock_guard<std::mutex> lock(mu_);
  return RunStatusLocked(run);
}

StatusOr<int64_t> ResultStore::CreateSweep(const std::string& name, const std::string& config_text) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Statement st,
                        conn_->Cached("INSERT INTO sweeps (name, config_text) VALUES (?1, ?2)"));
  BTRL_RETURN_IF_ERROR(st.BindText(1, name).BindText(2, config_text).Run());
  return conn_->LastInsertRowId();
}

Status ResultStore::FinishSweep(int64_t sweep) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached(std::string("UPDATE sweeps SET finished_at = ") +
                                                    kNow + " WHERE id = ?1"));
  BTRL_RETURN_IF_ERROR(st.Bind(1, sweep).Run());
  if (conn_->Changes() == 0) return NotFoundError("sweep " + std::to_string(sweep) + " does not exist");
  return Status::Ok();
}

Status ResultStore::SetSweepStopped(int64_t sweep, bool stopped) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached(std::string("UPDATE sweeps SET stopped_at = ") +
                                                    (stopped ? kNow : "NULL") + " WHERE id = ?1"));
  BTRL_RETURN_IF_ERROR(st.Bind(1, sweep).Run());
  if (conn_->Changes() == 0) return NotFoundError("sweep " + std::to_string(sweep) + " does not exist");
  return Status::Ok();
}

StatusOr<int64_t> ResultStore::FindOrCreateRun(const RunRecord& r) {
  if (r.task.empty() || r.method.empty()) return InvalidArgumentError("a run needs a task and a method");
  if (r.num_contexts < 1 || r.num_actions < 0 || r.seed_index < 0) {
    return InvalidArgumentError("a run needs num_contexts >= 1, num_actions >= 0, seed_index >= 0");
  }
  if (r.seeds_json.empty()) return InvalidArgumentError("a run needs its seeds_json");
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(*conn_));
  {
    BTRL_ASSIGN_OR_RETURN(Statement sweep, conn_->Cached("SELECT 1 FROM sweeps WHERE id = ?1"));
    BTRL_ASSIGN_OR_RETURN(bool found, sweep.Bind(1, r.sweep_id).Step());
    if (!found) return NotFoundError("sweep " + std::to_string(r.sweep_id) + " does not exist");
  }
  const std::string cell = r.task + " " + r.method + " contexts=" + std::to_string(r.num_contexts) +
                           " K=" + std::to_string(r.num_actions) +
                           " seed_index=" + std::to_string(r.seed_index);
  int64_t id = 0;
  {
    BTRL_ASSIGN_OR_RETURN(Statement find,
                          conn_->Cached("SELECT id, seed, seeds_json FROM runs WHERE sweep_id = ?1 "
                                        "AND task = ?2 AND method = ?3 AND num_contexts = ?4 AND "
                                        "num_actions = ?5 AND seed_index = ?6"));
    find.Bind(1, r.sweep_id).BindText(2, r.task).BindText(3, r.method).Bind(4, r.num_contexts)
        .Bind(5, r.num_actions).Bind(6, r.seed_index);
    BTRL_ASSIGN_OR_RETURN(bool found, find.Step());
    if (found) {
      id = find.Int(0);
      if (find.Int(1) != r.seed || find.Text(2) != r.seeds_json) {
        return FailedPreconditionError(RunName(id) + " (" + cell + ") is stored with seed " +
                                       std::to_string(find.Int(1)) + " and seeds " + find.Text(2) +
                                       ", not seed " + std::to_string(r.seed) + " and seeds " +
                                       r.seeds_json);
      }
      return id;  // nothing written: the rollback is a no-op
    }
  }
  BTRL_ASSIGN_OR_RETURN(Statement ins,
                        conn_->Cached("INSERT INTO runs (sweep_id, task, method, num_contexts, "
                                      "num_actions, seed_index, seed, seeds_json) "
                                      "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)"));
  ins.Bind(1, r.sweep_id).BindText(2, r.task).BindText(3, r.method).Bind(4, r.num_contexts)
      .Bind(5, r.num_actions).Bind(6, r.seed_index).Bind(7, r.seed).BindText(8, r.seeds_json);
  BTRL_RETURN_IF_ERROR(Describe(ins.Run(), "run " + cell));
  id = conn_->LastInsertRowId();
  BTRL_RETURN_IF_ERROR(txn.Commit());
  return id;
}

Status ResultStore::SetContexts(int64_t run, ContextSetKind kind,
                                const std::vector<std::vector<double>>& values) {
  const std::string what = std::string(ContextSetKindName(kind)) + " contexts of " + RunName(run);
  if (values.empty()) return InvalidArgumentError(what + ": no contexts");
  std::vector<std::string> texts;
  for (size_t i = 0; i < values.size(); ++i) {
    if (values[i].empty() || values[i].size() != values[0].size()) {
      return InvalidArgumentError(what + ": context " + std::to_string(i) + " has " +
                                  std::to_string(values[i].size()) + " values, context 0 has " +
                                  std::to_string(values[0].size()));
    }
    BTRL_ASSIGN_OR_RETURN(std::string t,
                          internal::NumberListJson(values[i], what + ": context " + std::to_string(i)));
    texts.push_back(std::move(t));
  }
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(*conn_));
  BTRL_RETURN_IF_ERROR(RunStatusLocked(run).status());
  std::vector<std::string> stored;
  {
    BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached("SELECT values_json FROM contexts WHERE "
                                                      "run_id = ?1 AND kind = ?2 ORDER BY idx"));
    st.Bind(1, run).BindText(2, ContextSetKindName(kind));
    while (true) {
      BTRL_ASSIGN_OR_RETURN(bool row, st.Step());
      if (!row) break;
      stored.push_back(st.Text(0));
    }
  }
  if (!stored.empty()) {
    if (stored.size() != texts.size()) {
      return FailedPreconditionError(what + ": " + std::to_string(stored.size()) +
                                     " are stored, refusing " + std::to_string(texts.size()));
    }
    for (size_t i = 0; i < texts.size(); ++i) {
      if (stored[i] != texts[i]) {
        return FailedPreconditionError(what + ": context " + std::to_string(i) + " is stored as " +
                                       stored[i] + ", refusing " + texts[i]);
      }
    }
    return Status::Ok();
  }
  BTRL_ASSIGN_OR_RETURN(Statement ins, conn_->Cached("INSERT INTO contexts (run_id, kind, idx, "
                                                     "values_json) VALUES (?1, ?2, ?3, ?4)"));
  for (size_t i = 0; i < texts.size(); ++i) {
    ins.Bind(1, run).BindText(2, ContextSetKindName(kind)).Bind(3, static_cast<int64_t>(i))
        .BindText(4, texts[i]);
    BTRL_RETURN_IF_ERROR(ins.Run().WithContext(what));
    ins.Reset();
  }
  return txn.Commit();
}

Status ResultStore::MarkRunStarted(int64_t run) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Statement st,
                        conn_->Cached(std::string("UPDATE runs SET status = 'running', attempts = "
                                                  "attempts + 1, error = NULL, finished_at = NULL, "
                                                  "started_at = ") +
                                      kNow + " WHERE id = ?1 AND status <> 'finished'"));
  BTRL_RETURN_IF_ERROR(st.Bind(1, run).Run());
  if (conn_->Changes() == 1) return Status::Ok();
  BTRL_RETURN_IF_ERROR(RunStatusLocked(run).status());
  return FailedPreconditionError(RunName(run) + " is already finished");
}

Status ResultStore::MarkRunFailed(int64_t run, const std::string& error) {
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Statement st,
                        conn_->Cached(std::string("UPDATE runs SET status = 'failed', error = ?2, "
                                                  "finished_at = ") +
                                      kNow + " WHERE id = ?1 AND status <> 'finished'"));
  BTRL_RETURN_IF_ERROR(st.Bind(1, run).BindText(2, error).Run());
  if (conn_->Changes() == 1) return Status::Ok();
  BTRL_RETURN_IF_ERROR(RunStatusLocked(run).status());
  return FailedPreconditionError(RunName(run) + " is already finished");
}

Status ResultStore::CommitCheckpoint(int64_t run, const CheckpointWrite& w) {
  BTRL_RETURN_IF_ERROR(ValidateCheckpoint(run, w));
  // Checksums outside the lock and the transaction.
  const uint32_t state_crc = Crc32c(w.state);
  const uint32_t replay_crc = Crc32c(w.replay_data);
  const std::string at = RunName(run) + " checkpoint at episode " + std::to_string(w.episode);

  std::lock_guard<std::mutex> lock(mu_);
  {
    BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(*conn_));
    BTRL_ASSIGN_OR_RETURN(std::string status, RunStatusLocked(run));
    if (status == "finished") return FailedPreconditionError(RunName(run) + " is already finished");
    int prev_episode = -1;
    int64_t prev_rows = 0;
    {
      BTRL_ASSIGN_OR_RETURN(Statement st,
                            conn_->Cached("SELECT episode, replay_rows FROM checkpoints WHERE "
                                          "run_id = ?1 ORDER BY episode DESC LIMIT 1"));
      BTRL_ASSIGN_OR_RETURN(bool row, st.Bind(1, run).Step());
      if (row) {
        prev_episode = static_cast<int>(st.Int(0));
        prev_rows = st.Int(1);
      }
    }
    const std::string after_prev =
        prev_episode < 0 ? std::string(" (no checkpoint yet)")
                         : " (the previous checkpoint is at episode " + std::to_string(prev_episode) + ")";
    if (w.episode <= prev_episode) {
      return FailedPreconditionError(at + " is not newer than the stored one at episode " +
                                     std::to_string(prev_episode) +
                                     " (when resuming from an older checkpoint, DiscardAfter it first)");
    }
    for (const EpisodeRow& e : w.episodes) {
      if (e.episode < prev_episode) {
        return InvalidArgumentError(at + ": episode " + std::to_string(e.episode) +
                                    " belongs to an earlier checkpoint" + after_prev);
      }
    }
    for (const CurveRow& c : w.curve) {
      if (c.episode <= prev_episode) {
        return InvalidArgumentError(at + ": curve point at episode " + std::to_string(c.episode) +
                                    " belongs to an earlier checkpoint" + after_prev);
      }
    }
    // The new replay rows must continue the stored ones; skipping rows is only allowed for rows
    // that are already dead (overwritten in the ring buffer).
    const int64_t dead_before = w.replay_total_rows - w.replay_capacity;
    if (w.replay_first_row < prev_rows ||
        (w.replay_first_row > prev_rows && w.replay_first_row > dead_before)) {
      return FailedPreconditionError(at + ": replay rows start at " +
                                     std::to_string(w.replay_first_row) + " but the stored ones end at " +
                                     std::to_string(prev_rows));
    }

    BTRL_ASSIGN_OR_RETURN(Statement ep,
                          conn_->Cached("INSERT INTO episodes (run_id, episode, context_idx, "
                                        "episode_return, outcome, steps, transitions, worker, "
                                        "wall_ms) VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)"));
    for (const EpisodeRow& e : w.episodes) {
      ep.Bind(1, run).Bind(2, e.episode).Bind(3, e.context_idx).Bind(4, e.episode_return)
          .BindText(5, e.outcome).Bind(6, e.steps).Bind(7, e.transitions).BindText(8, e.worker)
          .Bind(9, e.wall_ms);
      BTRL_RETURN_IF_ERROR(Describe(ep.Run(), "episode " + std::to_string(e.episode) + " of " + RunName(run)));
      ep.Reset();
    }
    BTRL_ASSIGN_OR_RETURN(Statement cv,
                          conn_->Cached("INSERT INTO curve (run_id, episode, mean_return, "
                                        "collisions, successes) VALUES (?1, ?2, ?3, ?4, ?5)"));
    for (const CurveRow& c : w.curve) {
      cv.Bind(1, run).Bind(2, c.episode).Bind(3, c.mean_return).Bind(4, c.collisions)
          .Bind(5, c.successes);
      BTRL_RETURN_IF_ERROR(Describe(cv.Run(), "curve point at episode " + std::to_string(c.episode) +
                                                  " of " + RunName(run)));
      cv.Reset();
    }
    if (w.replay_num_rows > 0) {
      BTRL_ASSIGN_OR_RETURN(Statement rl,
                            conn_->Cached("INSERT INTO replay_log (run_id, first_row, num_rows, "
                                          "row_bytes, data_crc32c, data) VALUES (?1, ?2, ?3, ?4, ?5, ?6)"));
      rl.Bind(1, run).Bind(2, w.replay_first_row).Bind(3, w.replay_num_rows)
          .Bind(4, static_cast<int64_t>(w.replay_data.size()) / w.replay_num_rows)
          .Bind(5, static_cast<int64_t>(replay_crc)).BindBlob(6, w.replay_data);
      BTRL_RETURN_IF_ERROR(Describe(rl.Run(), "replay chunk at row " +
                                                  std::to_string(w.replay_first_row) + " of " + RunName(run)));
    }
    BTRL_ASSIGN_OR_RETURN(Statement cp,
                          conn_->Cached("INSERT INTO checkpoints (run_id, episode, replay_rows, "
                                        "replay_capacity, state_bytes, state_crc32c, state) "
                                        "VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7)"));
    cp.Bind(1, run).Bind(2, w.episode).Bind(3, w.replay_total_rows).Bind(4, w.replay_capacity)
        .Bind(5, static_cast<int64_t>(w.state.size())).Bind(6, static_cast<int64_t>(state_crc))
        .BindBlob(7, w.state);
    BTRL_RETURN_IF_ERROR(Describe(cp.Run(), at));
    BTRL_RETURN_IF_ERROR(txn.Commit().WithContext(at));
  }
  // The checkpoint is durable; failing to prune only costs space until the next checkpoint.
  if (Status s = PruneCheckpoints(run); !s.ok()) {
    BTRL_LOG(WARNING) << path_ << ": pruning old checkpoints of " << RunName(run) << ": " << s;
  }
  return Status::Ok();
}

Status ResultStore::PruneCheckpoints(int64_t run) {
  BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(*conn_));
  BTRL_ASSIGN_OR_RETURN(Statement old,
                        conn_->Cached("DELETE FROM checkpoints WHERE run_id = ?1 AND episode < "
                                      "(SELECT episode FROM checkpoints WHERE run_id = ?1 "
                                      "ORDER BY episode DESC LIMIT 1 OFFSET 1)"));
  BTRL_RETURN_IF_ERROR(old.Bind(1, run).Run());
  // The oldest row a kept checkpoint can still need.
  BTRL_ASSIGN_OR_RETURN(Statement need,
                        conn_->Cached("SELECT MIN(MAX(0, replay_rows - replay_capacity)) FROM "
                                      "checkpoints WHERE run_id = ?1"));
  BTRL_ASSIGN_OR_RETURN(bool row, need.Bind(1, run).Step());
  if (row && !need.IsNull(0)) {
    BTRL_ASSIGN_OR_RETURN(Statement dead, conn_->Cached("DELETE FROM replay_log WHERE run_id = ?1 "
                                                        "AND first_row + num_rows <= ?2"));
    BTRL_RETURN_IF_ERROR(dead.Bind(1, run).Bind(2, need.Int(0)).Run());
  }
  return txn.Commit();
}

StatusOr<std::optional<StoredCheckpoint>> ResultStore::LatestCheckpoint(int64_t run) {
  std::lock_guard<std::mutex> lock(mu_);
  return internal::LatestVerifiedCheckpoint(*conn_, run);
}

StatusOr<std::string> ResultStore::ReadReplayRows(int64_t run, int64_t from_row, int64_t to_row) {
  std::lock_guard<std::mutex> lock(mu_);
  return internal::ReadReplayRows(*conn_, run, from_row, to_row);
}

Status ResultStore::DiscardAfter(int64_t run, int first_episode) {
  if (first_episode < 0) return InvalidArgumentError("DiscardAfter: negative episode");
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(*conn_));
  BTRL_ASSIGN_OR_RETURN(std::string status, RunStatusLocked(run));
  if (status == "finished") return FailedPreconditionError(RunName(run) + " is already finished");
  bool has_checkpoint = false;
  int64_t keep_rows = 0;
  {
    BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached("SELECT replay_rows FROM checkpoints WHERE "
                                                      "run_id = ?1 AND episode = ?2"));
    BTRL_ASSIGN_OR_RETURN(has_checkpoint, st.Bind(1, run).Bind(2, first_episode).Step());
    if (has_checkpoint) keep_rows = st.Int(0);
  }
  if (!has_checkpoint && first_episode > 0) {
    return FailedPreconditionError(RunName(run) + " has no checkpoint at episode " +
                                   std::to_string(first_episode) + " to roll back to");
  }
  {
    BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached("SELECT count(*) FROM replay_log WHERE "
                                                      "run_id = ?1 AND first_row < ?2 AND "
                                                      "first_row + num_rows > ?2"));
    BTRL_RETURN_IF_ERROR(st.Bind(1, run).Bind(2, keep_rows).Step().status());
    if (st.Int(0) != 0) {
      return DataLossError(RunName(run) + ": a replay chunk straddles row " +
                           std::to_string(keep_rows) + ", the end of the checkpoint at episode " +
                           std::to_string(first_episode));
    }
  }
  struct Delete {
    const char* sql;
    int64_t arg;
  };
  const Delete deletes[] = {
      {"DELETE FROM checkpoints WHERE run_id = ?1 AND episode > ?2", first_episode},
      {"DELETE FROM replay_log WHERE run_id = ?1 AND first_row >= ?2", keep_rows},
      {"DELETE FROM episodes WHERE run_id = ?1 AND episode >= ?2", first_episode},
      // With the checkpoint, its own curve point (at first_episode) stays.
      {"DELETE FROM curve WHERE run_id = ?1 AND episode >= ?2",
       has_checkpoint ? first_episode + 1 : first_episode},
  };
  for (const Delete& d : deletes) {
    BTRL_ASSIGN_OR_RETURN(Statement st, conn_->Cached(d.sql));
    BTRL_RETURN_IF_ERROR(st.Bind(1, run).Bind(2, d.arg).Run());
  }
  return txn.Commit();
}

Status ResultStore::FinishRun(int64_t run, const std::vector<EvaluationRow>& eval) {
  const std::string what = "evaluation of " + RunName(run);
  if (eval.empty()) return InvalidArgumentError(what + ": no validation contexts");
  std::vector<std::string> contexts;
  for (const EvaluationRow& e : eval) {
    const std::string c = what + ": context " + std::to_string(e.context_idx);
    if (!std::isfinite(e.episode_return)) return InvalidArgumentError(c + ": return is not finite");
    if (e.outcome.empty()) return InvalidArgumentError(c + ": empty outcome");
    BTRL_ASSIGN_OR_RETURN(std::string json, internal::NumberListJson(e.context, c));
    contexts.push_back(std::move(json));
  }
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(*conn_));
  BTRL_ASSIGN_OR_RETURN(std::string status, RunStatusLocked(run));
  if (status == "finished") return FailedPreconditionError(RunName(run) + " is already finished");
  BTRL_ASSIGN_OR_RETURN(Statement ins,
                        conn_->Cached("INSERT INTO evaluations (run_id, context_idx, context_json, "
                                      "episode_return, outcome, steps) VALUES (?1, ?2, ?3, ?4, ?5, ?6)"));
  for (size_t i = 0; i < eval.size(); ++i) {
    const EvaluationRow& e = eval[i];
    ins.Bind(1, run).Bind(2, e.context_idx).BindText(3, contexts[i]).Bind(4, e.episode_return)
        .BindText(5, e.outcome).Bind(6, e.steps);
    BTRL_RETURN_IF_ERROR(Describe(ins.Run(), what + ": context " + std::to_string(e.context_idx)));
    ins.Reset();
  }
  BTRL_ASSIGN_OR_RETURN(Statement fin,
                        conn_->Cached(std::string("UPDATE runs SET status = 'finished', error = "
                                                  "NULL, finished_at = ") +
                                      kNow + " WHERE id = ?1"));
  BTRL_RETURN_IF_ERROR(fin.Bind(1, run).Run());
  BTRL_ASSIGN_OR_RETURN(Statement replay, conn_->Cached("DELETE FROM replay_log WHERE run_id = ?1"));
  BTRL_RETURN_IF_ERROR(replay.Bind(1, run).Run());
  return txn.Commit();
}

Status ResultStore::RecordWorker(const std::string& name, const std::string& host, int64_t pid) {
  if (name.empty()) return InvalidArgumentError("a worker needs a name");
  std::lock_guard<std::mutex> lock(mu_);
  BTRL_ASSIGN_OR_RETURN(Statement st,
                        conn_->Cached(std::string("INSERT INTO workers (name, host, pid) VALUES "
                                                  "(?1, ?2, ?3) ON CONFLICT (name) DO UPDATE SET "
                                                  "host = excluded.host, pid = excluded.pid, "
                                                  "last_seen = ") +
                                      kNow));
  return st.BindText(1, name).BindText(2, host).Bind(3, pid).Run();
}

}  // namespace btrl::storage
