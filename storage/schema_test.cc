// Schema versions and migrations: what opening a database of each kind does, and that every
// refusal leaves the file byte-for-byte as it was.
#include "storage/schema.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "storage/internal/migrate.h"
#include "storage/result_reader.h"
#include "storage/result_store.h"
#include "storage/testing/temp_dir.h"

namespace btrl::storage {
namespace {

using testing::ReadFileBytes;
using testing::TempDir;
using testing::WriteFileBytes;

// Runs SQL on the file with a plain connection, as a user with the sqlite3 shell would.
void RawExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  EXPECT_EQ(rc, SQLITE_OK) << (err ? err : "");
  sqlite3_free(err);
  sqlite3_close(db);
}

int64_t RawInt(const std::string& path, const std::string& sql) {
  auto conn = internal::Connection::Open(path, SQLITE_OPEN_READONLY);
  BTRL_CHECK(conn.ok()) << conn.status();
  auto v = (*conn)->QueryInt(sql);
  BTRL_CHECK(v.ok()) << v.status();
  return *v;
}

// A btrl database with one sweep, closed (checkpointed back into the main file).
void MakeBtrlDb(const std::string& path) {
  auto store = ResultStore::Open(path);
  ASSERT_TRUE(store.ok()) << store.status();
  ASSERT_TRUE((*store)->CreateSweep("s", "task: \"obstacle2d\"").ok());
}

// Expects both the writer and a reader to refuse `path` with `code` and a message containing
// `text`, and the file's bytes to be unchanged afterwards.
void ExpectRefusedUntouched(const std::string& path, StatusCode code, const std::string& text) {
  const std::string before = ReadFileBytes(path);
  auto store = ResultStore::Open(path);
  ASSERT_FALSE(store.ok());
  EXPECT_EQ(store.status().code(), code) << store.status();
  EXPECT_NE(store.status().message().find(text), std::string::npos) << store.status();
  EXPECT_NE(store.status().message().find(path), std::string::npos) << "names the file: " << store.status();
  auto reader = ResultReader::Open(path);
  ASSERT_FALSE(reader.ok());
  EXPECT_EQ(reader.status().code(), code) << reader.status();
  EXPECT_NE(reader.status().message().find(text), std::string::npos) << reader.status();
  EXPECT_EQ(ReadFileBytes(path), before) << "the refused file changed";
  EXPECT_FALSE(std::filesystem::exists(path + ".v0.bak"));
}

TEST(SchemaTest, MigrationsAreNumberedOneToLatest) {
  auto m = Migrations();
  ASSERT_EQ(static_cast<int>(m.size()), kSchemaVersion);
  for (size_t i = 0; i < m.size(); ++i) EXPECT_EQ(m[i].version, static_cast<int>(i) + 1);
}

TEST(SchemaTest, NewFileGetsLatestSchemaWalAndNoBackup) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  {
    auto store = ResultStore::Open(db);
    ASSERT_TRUE(store.ok()) << store.status();
    EXPECT_EQ((*store)->opened_from_version(), 0);
    EXPECT_EQ((*store)->migration_backup(), "");
  }
  EXPECT_EQ(RawInt(db, "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(RawInt(db, "PRAGMA application_id"), kApplicationId);
  EXPECT_EQ(RawInt(db, "SELECT count(*) FROM schema_migrations"), kSchemaVersion);
  EXPECT_EQ(RawInt(db, "SELECT count(*) FROM sqlite_schema WHERE type = 'view'"), 3);
  auto conn = internal::Connection::Open(db, SQLITE_OPEN_READONLY);
  EXPECT_EQ(*(*conn)->QueryText("PRAGMA journal_mode"), "wal");
  for (const auto& f : std::filesystem::directory_iterator(dir.path())) {
    EXPECT_EQ(f.path().string().find(".bak"), std::string::npos) << f.path();
  }
}

TEST(SchemaTest, ReopeningTheLatestVersionChangesNothingAndTakesNoBackup) {
  TempDir dir;
  const std::string db = dir.File("r.db");
  MakeBtrlDb(db);
  auto store = ResultStore::Open(db);
  ASSERT_TRUE(store.ok()) << store.status();
  EXPECT_EQ((*store)->opened_from_version(), kSchemaVersion);
  EXPECT_EQ((*store)->migration_backup(), "");
  EXPECT_EQ(RawInt(db, "SELECT count(*) FROM schema_migrations"), kSchemaVersion);
}

// The migration machinery on a two-version schema: a version-1 database built by hand with the
// sqlite3 C API is migrated to version 2 after a backup that still holds version 1.
TEST(SchemaTest, OlderDatabaseIsBackedUpThenMigratedForwardKeepingItsRows) {
  static constexpr Migration kTwoVersions[] = {
      {1, "things", "CREATE TABLE things (a INTEGER NOT NULL)"},
      {2, "things.b", "ALTER TABLE things ADD COLUMN b INTEGER NOT NULL DEFAULT 7"},
  };
  TempDir dir;
  const std::string db = dir.File("old.db");
  RawExec(db, "CREATE TABLE things (a INTEGER NOT NULL); INSERT INTO things VALUES (41), (42);"
              "PRAGMA user_version = 1; PRAGMA application_id = " + std::to_string(kApplicationId));
  const std::string v1_bytes = ReadFileBytes(db);

  auto conn = internal::Connection::Open(db, SQLITE_OPEN_READWRITE);
  ASSERT_TRUE(conn.ok());
  auto state = internal::InspectSchema(**conn);
  ASSERT_TRUE(state.ok()) << state.status();
  EXPECT_EQ(state->version, 1);
  EXPECT_FALSE(state->empty);
  EXPECT_NE(internal::CheckReadable(*state, db, 2).message().find("run `btrl db migrate --db " + db),
            std::string::npos);
  auto report = internal::MigrateForward(**conn, *state, kTwoVersions);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->from_version, 1);
  EXPECT_EQ(report->to_version, 2);
  EXPECT_EQ(report->backup_path, db + ".v1.bak");
  conn->reset();

  EXPECT_EQ(ReadFileBytes(db + ".v1.bak").size(), v1_bytes.size());
  EXPECT_EQ(RawInt(db + ".v1.bak", "PRAGMA user_version"), 1);
  EXPECT_EQ(RawInt(db + ".v1.bak", "SELECT sum(a) FROM things"), 83);
  EXPECT_EQ(RawInt(db, "PRAGMA user_version"), 2);
  EXPECT_EQ(RawInt(db, "SELECT sum(a) + sum(b) FROM things"), 83 + 14);
  EXPECT_EQ(RawInt(db, "SELECT version FROM schema_migrations"), 2);
}

TEST(SchemaTest, SecondBackupOfTheSameVersionGetsAFreshName) {
  static constexpr Migration kOne[] = {{1, "t", "CREATE TABLE t (a)"}};
  TempDir dir;
  const std::string db = dir.File("x.db");
  WriteFileBytes(db + ".v0.bak", "an earlier backup");
  RawExec(db, "CREATE TABLE leftover (a); PRAGMA application_id = " + std::to_string(kApplicationId));
  auto conn = internal::Connection::Open(db, SQLITE_OPEN_READWRITE);
  auto state = internal::InspectSchema(**conn);
  ASSERT_TRUE(state.ok());
  auto report = internal::MigrateForward(**conn, *state, kOne);
  ASSERT_TRUE(report.ok()) << report.status();
  EXPECT_EQ(report->backup_path, db + ".v0.bak.2");
  EXPECT_EQ(ReadFileBytes(db + ".v0.bak"), "an earlier backup");
}

// The real Open path: a btrl-stamped file at version 0 that already holds data (say an
// interrupted hand-made setup) is backed up, then gets migration 1 on top.
TEST(SchemaTest, WriterBacksUpANonEmptyOlderDatabaseBeforeMigrating) {
  TempDir dir;
  const std::string db = dir.File("v0.db");
  RawExec(db, "CREATE TABLE notes (t TEXT); INSERT INTO notes VALUES ('keep me');"
              "PRAGMA application_id = " + std::to_string(kApplicationId));
  auto reader = ResultReader::Open(db);
  ASSERT_FALSE(reader.ok());
  EXPECT_NE(reader.status().message().find("schema version 0 is older than this btrl (" + std::to_string(kSchemaVersion) + "); run `btrl db migrate --db " + db),
            std::string::npos) << reader.status();
  {
    auto store = ResultStore::Open(db);
    ASSERT_TRUE(store.ok()) << store.status();
    EXPECT_EQ((*store)->opened_from_version(), 0);
    EXPECT_EQ((*store)->migration_backup(), db + ".v0.bak");
  }
  EXPECT_EQ(RawInt(db + ".v0.bak", "PRAGMA user_version"), 0);
  EXPECT_EQ(RawInt(db + ".v0.bak", "SELECT count(*) FROM sqlite_schema"), 1) << "the backup is the old file";
  EXPECT_EQ(RawInt(db + ".v0.bak", "SELECT count(*) FROM notes"), 1);
  EXPECT_EQ(RawInt(db, "PRAGMA user_version"), kSchemaVersion);
  EXPECT_EQ(RawInt(db, "SELECT count(*) FROM notes"), 1);
  EXPECT_TRUE(ResultReader::Open(db).ok());
}

TEST(SchemaTest, NewerSchemaVersionIsRefusedByWriterAndReaderUntouched) {
  TempDir dir;
  const std::string db = dir.File("new.db");
  MakeBtrlDb(db);
  RawExec(db, "PRAGMA user_version = " + std::to_string(kSchemaVersion + 1));
  ExpectRefusedUntouched(db, StatusCode::kFailedPrecondition,
                         "schema version " + std::to_string(kSchemaVersion + 1) +
                             " is newer than this btrl (" + std::to_string(kSchemaVersion) + ")");
}

TEST(SchemaTest, FileThatIsNotADatabaseIsRefusedUntouched) {
  TempDir dir;
  const std::string db = dir.File("notes.db");
  WriteFileBytes(db, std::string("these are my lab notes, not a database\n") + std::string(4000, 'n'));
  ExpectRefusedUntouched(db, StatusCode::kDataLoss, "is not a btrl results database");
  auto store = ResultStore::Open(db);
  EXPECT_NE(store.status().message().find("file is not a database"), std::string::npos) << store.status();
}

TEST(SchemaTest, ForeignSqliteDatabaseIsRefusedUntouched) {
  TempDir dir;
  const std::string db = dir.File("other.db");
  RawExec(db, "CREATE TABLE inventory (item TEXT); INSERT INTO inventory VALUES ('bolts')");
  ExpectRefusedUntouched(db, StatusCode::kFailedPrecondition,
                         "is an SQLite database but not a btrl results database");
}

TEST(SchemaTest, CorruptSchemaPageIsRefusedUntouched) {
  TempDir dir;
  const std::string db = dir.File("corrupt.db");
  MakeBtrlDb(db);
  std::string bytes = ReadFileBytes(db);
  // Page 1 holds the 100-byte file header, then the sqlite_schema b-tree: scribble over the
  // b-tree, keeping the header (so it is still recognisably SQLite and btrl).
  for (size_t i = 100; i < 4096 && i < bytes.size(); ++i) bytes[i] = static_cast<char>(0xA5);
  WriteFileBytes(db, bytes);
  ExpectRefusedUntouched(db, StatusCode::kDataLoss, "corrupt");
}

TEST(SchemaTest, MissingFileIsNotCreatedByReaderOrByWriterWithoutCreate) {
  TempDir dir;
  const std::string db = dir.File("missing.db");
  auto reader = ResultReader::Open(db);
  EXPECT_EQ(reader.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(reader.status().message(), db + " does not exist");
  OpenOptions no_create;
  no_create.create_if_missing = false;
  EXPECT_EQ(ResultStore::Open(db, no_create).status().code(), StatusCode::kNotFound);
  EXPECT_FALSE(std::filesystem::exists(db));
}

TEST(SchemaTest, EmptyFileIsCreatedByTheWriterButRefusedByReaders) {
  TempDir dir;
  const std::string db = dir.File("empty.db");
  WriteFileBytes(db, "");
  auto reader = ResultReader::Open(db);
  EXPECT_EQ(reader.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(reader.status().message().find("empty database"), std::string::npos) << reader.status();
  EXPECT_TRUE(ResultStore::Open(db).ok());
  EXPECT_TRUE(ResultReader::Open(db).ok());
}

}  // namespace
}  // namespace btrl::storage
