// The results database schema: its version and the ordered migrations that build it.
// PERSISTED: this is the on-disk format of every btrl database. Never edit a released migration;
// add a new one (version N + 1) and bump kSchemaVersion. Migration i turns a database at version
// i - 1 into version i; migration 1 creates everything. The text of each migration documents its
// tables, columns, indexes and views (read it with `btrl sql "SELECT sql FROM sqlite_schema"`).
//
// A btrl database is recognised by PRAGMA application_id = kApplicationId; its version is
// PRAGMA user_version (both in the file header), and the table schema_migrations records when
// each migration was applied.
//
// Thread safety: constants.
#pragma once

#include <cstdint>
#include <span>

namespace btrl::storage {

// 'btrl' in ASCII.
inline constexpr int32_t kApplicationId = 0x6274726c;

// The schema version this code writes and reads.
inline constexpr int kSchemaVersion = 2;

struct Migration {
  int version;              // the version it produces
  const char* description;  // one line, recorded in schema_migrations
  const char* sql;          // statements run in one transaction
};

// The migrations, in order: element i produces version i + 1; the last produces kSchemaVersion.
std::span<const Migration> Migrations();

}  // namespace btrl::storage
