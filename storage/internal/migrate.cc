#include "storage/internal/migrate.h"

#include <cstdio>

#include "storage/internal/backup.h"

namespace btrl::storage::internal {
namespace {

std::string Hex(int32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", static_cast<uint32_t>(v));
  return buf;
}

Status NewerThanCode(const std::string& path, int version, int latest) {
  return FailedPreconditionError(path + ": schema version " + std::to_string(version) +
                                 " is newer than this btrl (" + std::to_string(latest) +
                                 "); use a newer btrl");
}

}  // namespace

StatusOr<SchemaState> InspectSchema(Connection& conn) {
  const std::string& path = conn.path();
  SchemaState st;
  auto app = conn.QueryInt("PRAGMA application_id");
  if (!app.ok()) {
    if (app.status().code() == StatusCode::kDataLoss) {
      // SQLite's own words ("file is not a database"), without the SQL that hit them.
      return DataLossError(path + " is not a btrl results database: " + sqlite3_errmsg(conn.get()));
    }
    return app.status().WithContext(path);
  }
  st.application_id = static_cast<int32_t>(*app);
  auto version = conn.QueryInt("PRAGMA user_version");
  if (!version.ok()) return version.status().WithContext(path);
  st.version = static_cast<int>(*version);
  auto objects = conn.QueryInt("SELECT count(*) FROM sqlite_schema");
  if (!objects.ok()) {
    return DataLossError(path + " is corrupt (" + objects.status().message() +
                         "); see `btrl db check --db " + path + "`");
  }
  st.empty = *objects == 0;
  if (st.application_id != kApplicationId && !(st.empty && st.application_id == 0)) {
    return FailedPreconditionError(
        path + " is an SQLite database but not a btrl results database (application_id " +
        Hex(st.application_id) + ", expected " + Hex(kApplicationId) + ")");
  }
  return st;
}

Status CheckReadable(const SchemaState& state, const std::string& path, int latest) {
  if (state.empty) {
    return FailedPreconditionError(path + " is an empty database, not a btrl results database");
  }
  if (state.version > latest) return NewerThanCode(path, state.version, latest);
  if (state.version < latest) {
    return FailedPreconditionError(path + ": schema version " + std::to_string(state.version) +
                                   " is older than this btrl (" + std::to_string(latest) +
                                   "); run `btrl db migrate --db " + path +
                                   "` (it keeps a backup)");
  }
  return Status::Ok();
}

Status CheckWritable(const SchemaState& state, const std::string& path, int latest) {
  if (state.version > latest) return NewerThanCode(path, state.version, latest);
  return Status::Ok();
}

StatusOr<MigrationReport> MigrateForward(Connection& conn, const SchemaState& state,
                                         std::span<const Migration> migrations) {
  const int latest = migrations.empty() ? 0 : migrations.back().version;
  MigrationReport report{state.version, state.version, ""};
  BTRL_RETURN_IF_ERROR(CheckWritable(state, conn.path(), latest));
  if (state.version == latest) return report;
  if (!state.empty) {
    report.backup_path =
        UnusedFileName(conn.path() + ".v" + std::to_string(state.version) + ".bak");
    BTRL_RETURN_IF_ERROR(BackupTo(conn, report.backup_path)
                             .WithContext("backup before migrating " + conn.path()));
  }
  for (const Migration& m : migrations) {
    if (m.version <= state.version) continue;
    BTRL_ASSIGN_OR_RETURN(Transaction txn, Transaction::Begin(conn));
    // Another process may have migrated while we waited for the write lock.
    BTRL_ASSIGN_OR_RETURN(int64_t now, conn.QueryInt("PRAGMA user_version"));
    if (now >= m.version) continue;
    const std::string what = "migration " + std::to_string(m.version) + " of " + conn.path();
    BTRL_RETURN_IF_ERROR(conn.Exec(m.sql).WithContext(what));
    BTRL_RETURN_IF_ERROR(conn.Exec(
        "CREATE TABLE IF NOT EXISTS schema_migrations ("
        "version INTEGER PRIMARY KEY, description TEXT NOT NULL, applied_at TEXT NOT NULL)"));
    BTRL_ASSIGN_OR_RETURN(Statement ins,
                          conn.Prepare("INSERT INTO schema_migrations VALUES "
                                       "(?1, ?2, strftime('%Y-%m-%dT%H:%M:%fZ', 'now'))"));
    BTRL_RETURN_IF_ERROR(ins.Bind(1, m.version).BindText(2, m.description).Run().WithContext(what));
    BTRL_RETURN_IF_ERROR(conn.Exec("PRAGMA user_version = " + std::to_string(m.version)));
    BTRL_RETURN_IF_ERROR(conn.Exec("PRAGMA application_id = " + std::to_string(kApplicationId)));
    BTRL_RETURN_IF_ERROR(txn.Commit().WithContext(what));
    report.to_version = m.version;
  }
  report.to_version = latest;
  return report;
}

}  // namespace btrl::storage::internal
