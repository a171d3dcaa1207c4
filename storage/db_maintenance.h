// Maintenance of a results database file: the checks of `btrl db check`, a consistent copy for
// `btrl db backup` and the explicit forward migration of `btrl db migrate`. Check and backup open
// the file read-only, so they are safe while a ResultStore writes.
//
// Thread safety: free functions; each opens its own connection.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/common/status.h"

namespace btrl::storage {

struct DbCheckReport {
  std::string path;
  int64_t file_bytes = 0;
  bool is_btrl = false;           // an SQLite file with btrl's application_id
  int schema_version = 0;         // PRAGMA user_version
  std::string journal_mode;       // "wal" once a ResultStore has opened it
  int64_t page_size = 0, page_count = 0, freelist_pages = 0;
  bool integrity_ok = false;      // PRAGMA integrity_check said "ok"
  std::vector<std::pair<std::string, int64_t>> table_rows;  // btrl tables present: row counts
  int checkpoints_verified = 0;   // checkpoints whose state and replay rows check out
  int replay_chunks_verified = 0; // replay-log chunks whose CRC-32C matches
  // Every finding that makes the database not OK, one line each (integrity_check messages, a
  // foreign schema version, corrupt checkpoints, ...).
  std::vector<std::string> problems;

  bool ok() const { return problems.empty(); }
};

// Runs every check it can and reports the findings. Fails (kNotFound) only when there is no file;
// a file that is not a database, a corrupt one or one of another version gives a report that is
// not ok(). Verifying checkpoints reads every blob: expect about a second per GB.
StatusOr<DbCheckReport> CheckDatabase(const std::string& path);

// Copies the btrl database at `path` to the new file `to` with the online backup API: a
// consistent snapshot even while a writer runs (kAlreadyExists if `to` exists; a file that is not
// a btrl database is refused).
Status BackupDatabase(const std::string& path, const std::string& to);

struct MigrationResult {
  int from_version = 0;
  int to_version = 0;
  std::string backup_path;  // empty when there was nothing to migrate
};

// Migrates an existing database forward to kSchemaVersion, backing it up first (as
// ResultStore::Open does). Refuses a missing file, a non-btrl file and a newer version.
StatusOr<MigrationResult> MigrateDatabase(const std::string& path);

}  // namespace btrl::storage
