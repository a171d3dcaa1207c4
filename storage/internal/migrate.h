// Recognising a btrl database and moving its schema forward. Inspecting reads the file header and
// schema only (the file is not changed), so every refusal leaves the database byte-identical.
//
// Thread safety: uses the connection for the duration of each call.
#pragma once

#include <cstdint>
#include <span>
#include <string>

#include "core/common/status.h"
#include "storage/internal/sqlite.h"
#include "storage/schema.h"

namespace btrl::storage::internal {

struct SchemaState {
  int32_t application_id = 0;
  int version = 0;     // PRAGMA user_version
  bool empty = false;  // no tables, views or indexes at all (a new file)
};

// Reads what `conn` holds. Fails with kDataLoss for a file that is not an SQLite database or is
// corrupt, and kFailedPrecondition for an SQLite database that is not a btrl one; messages name
// the file.
StatusOr<SchemaState> InspectSchema(Connection& conn);

// OK when a reader of `latest` can read a database in `state`; else kFailedPrecondition saying
// what to do (`btrl db migrate` for an older version, a newer btrl for a newer one).
Status CheckReadable(const SchemaState& state, const std::string& path, int latest);

// OK when the writer of `latest` may open a database in `state` (migrating it forward if older).
Status CheckWritable(const SchemaState& state, const std::string& path, int latest);

struct MigrationReport {
  int from_version = 0;
  int to_version = 0;
  std::string backup_path;  // empty when no backup was needed (new file, or nothing to do)
};

// Applies the migrations after state.version, each in its own transaction that also sets
// user_version, application_id and a schema_migrations row. A non-empty database is first
// copied to "<path>.v<old version>.bak" (online backup). Refuses a version newer than the last
// migration. Safe against a concurrent migrator: versions already applied are skipped.
StatusOr<MigrationReport> MigrateForward(Connection& conn, const SchemaState& state,
                                         std::span<const Migration> migrations);

}  // namespace btrl::storage::internal
