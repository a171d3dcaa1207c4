#include "storage/db_maintenance.h"

#include <filesystem>
#include <system_error>

#include "storage/crc32c.h"
#include "storage/internal/backup.h"
#include "storage/internal/migrate.h"
#include "storage/internal/run_queries.h"
#include "storage/internal/sqlite.h"
#include "storage/result_store.h"
#include "storage/schema.h"

namespace btrl::storage {

using internal::Connection;
using internal::Statement;

namespace {

constexpr const char* kTables[] = {"sweeps",      "runs",        "contexts",   "episodes",
                                   "curve",       "evaluations", "checkpoints", "replay_log",
                                   "workers",     "schema_migrations"};

// integrity_check, then the checksums of every checkpoint and replay chunk.
void CheckContents(Connection& conn, DbCheckReport* r) {
  auto problem = [&](const std::string& m) { r->problems.push_back(m); };
  // Runs `sql`, calling row(st) on each row; a failing query is a problem named `what`.
  auto scan = [&](const char* sql, const char* what, auto&& row) {
    auto st = conn.Prepare(sql);
    const Status s = st.ok() ? internal::ForEachRow(*st, row) : st.status();
    if (!s.ok()) problem(std::string(what) + ": " + s.message());
  };
  scan("PRAGMA integrity_check(100)", "integrity_check", [&](const Statement& st) {
    const std::string line = st.Text(0);
    if (line == "ok") r->integrity_ok = true;
    else problem("integrity_check: " + line);
    return Status::Ok();
  });
  for (const char* table : kTables) {
    auto exists = conn.QueryInt(std::string("SELECT count(*) FROM sqlite_schema WHERE type = 'table' "
                                            "AND name = '") + table + "'");
    if (!exists.ok() || *exists == 0) continue;
    auto n = conn.QueryInt(std::string("SELECT count(*) FROM ") + table);
    if (n.ok()) r->table_rows.emplace_back(table, *n);
    else problem(std::string("count ") + table + ": " + n.status().message());
  }
  if (!r->is_btrl || r->schema_version != kSchemaVersion) return;  // columns may differ

  // Each checkpoint must verify (state CRC, replay rows present) and each replay chunk its CRC.
  scan((std::string(internal::kCheckpointColumns) + " ORDER BY c.run_id, c.episode").c_str(),
       "checkpoints", [&](const Statement& st) -> Status {
         const internal::CheckpointRow c = internal::CheckpointRowAt(st);
         BTRL_ASSIGN_OR_RETURN(std::string bad, internal::CheckpointProblem(conn, c));
         if (bad.empty()) {
           ++r->checkpoints_verified;
         } else {
           problem("checkpoint at episode " + std::to_string(c.episode) + " of run " +
                   std::to_string(c.run) + ": " + bad);
         }
         return Status::Ok();
       });
  scan("SELECT run_id, first_row, num_rows, row_bytes, data_crc32c, data FROM replay_log "
       "ORDER BY run_id, first_row",
       "replay_log", [&](const Statement& st) {
         const std::string_view data = st.Blob(5);
         if (static_cast<int64_t>(data.size()) == st.Int(2) * st.Int(3) &&
             Crc32c(data) == static_cast<uint32_t>(st.Int(4))) {
           ++r->replay_chunks_verified;
         } else {
           problem("replay chunk at row " + std::to_string(st.Int(1)) + " of run " +
                   std::to_string(st.Int(0)) + " is corrupt");
         }
         return Status::Ok();
       });
}

}  // namespace

StatusOr<DbCheckReport> CheckDatabase(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFoundError(path + " does not exist");
  DbCheckReport r;
  r.path = path;
  r.file_bytes = static_cast<int64_t>(std::filesystem::file_size(path, ec));
  BTRL_ASSIGN_OR_RETURN(std::unique_ptr<Connection> conn, Connection::Open(path, SQLITE_OPEN_READONLY));
  sqlite3_limit(conn->get(), SQLITE_LIMIT_ATTACHED, 0);
  auto state = internal::InspectSchema(*conn);
  if (!state.ok()) {
    r.problems.push_back(state.status().message());
    // A foreign SQLite database can still be integrity-checked; a non-database cannot.
    if (state.status().code() == StatusCode::kDataLoss) return r;
  } else {
    r.is_btrl = !state->empty;
    r.schema_version = state->version;
    if (Status s = internal::CheckReadable(*state, path, kSchemaVersion); !s.ok()) {
      r.problems.push_back(s.message());
    }
  }
  if (auto v = conn->QueryInt("PRAGMA user_version"); v.ok()) r.schema_version = static_cast<int>(*v);
  if (auto m = conn->QueryText("PRAGMA journal_mode"); m.ok()) r.journal_mode = *m;
  if (auto v = conn->QueryInt("PRAGMA page_size"); v.ok()) r.page_size = *v;
  if (auto v = conn->QueryInt("PRAGMA page_count"); v.ok()) r.page_count = *v;
  if (auto v = conn->QueryInt("PRAGMA freelist_count"); v.ok()) r.freelist_pages = *v;
  CheckContents(*conn, &r);
  return r;
}

Status BackupDatabase(const std::string& path, const std::string& to) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFoundError(path + " does not exist");
  BTRL_ASSIGN_OR_RETURN(std::unique_ptr<Connection> conn, Connection::Open(path, SQLITE_OPEN_READONLY));
  BTRL_ASSIGN_OR_RETURN(internal::SchemaState state, internal::InspectSchema(*conn));
  if (state.empty) return FailedPreconditionError(path + " is an empty database, not a btrl results database");
  return internal::BackupTo(*conn, to);
}

StatusOr<MigrationResult> MigrateDatabase(const std::string& path) {
  OpenOptions options;
  options.create_if_missing = false;
  BTRL_ASSIGN_OR_RETURN(std::unique_ptr<ResultStore> store, ResultStore::Open(path, options));
  return MigrationResult{store->opened_from_version(), kSchemaVersion, store->migration_backup()};
}

}  // namespace btrl::storage
