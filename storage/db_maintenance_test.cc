#include "storage/db_maintenance.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "storage/result_reader.h"
#include "storage/result_store.h"
#include "storage/schema.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"

namespace btrl::storage {
namespace {

using testing::FixtureCheckpoint;
using testing::ReadFileBytes;
using testing::TempDir;
using testing::WriteFileBytes;

void MakeDb(const std::string& db, int checkpoints) {
  auto store = ResultStore::Open(db);
  ASSERT_TRUE(store.ok()) << store.status();
  const int64_t sweep = *(*store)->CreateSweep("s", "");
  const int64_t run = *(*store)->FindOrCreateRun({sweep, "obstacle2d", "bt-sac", 5, 3, 0, 0, "{}"});
  for (int i = 0; i < checkpoints; ++i) {
    ASSERT_TRUE((*store)->CommitCheckpoint(run, FixtureCheckpoint(i == 0 ? -1 : 20 * i, 20 * (i + 1),
                                                                  100 * i, 100, 5000)).ok());
  }
}

TEST(DbMaintenanceTest, CheckOfAHealthyDatabaseIsOkWithVersionAndCounts) {
  TempDir dir;
  const std::string db = dir.File("ok.db");
  MakeDb(db, 3);
  auto r = CheckDatabase(db);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_TRUE(r->ok()) << r->problems.front();
  EXPECT_TRUE(r->integrity_ok);
  EXPECT_TRUE(r->is_btrl);
  EXPECT_EQ(r->schema_version, kSchemaVersion);
  EXPECT_EQ(r->journal_mode, "wal");
  EXPECT_EQ(r->checkpoints_verified, 2);
  EXPECT_EQ(r->replay_chunks_verified, 3);
  bool saw_episodes = false;
  for (const auto& [table, rows] : r->table_rows) {
    if (table == "episodes") {
      saw_episodes = true;
      EXPECT_EQ(rows, 60);
    }
  }
  EXPECT_TRUE(saw_episodes);
}

TEST(DbMaintenanceTest, FinishedRunsWithoutReplayLogsCheckOk) {
  TempDir dir;
  const std::string db = dir.File("done.db");
  MakeDb(db, 2);
  {
    auto store = ResultStore::Open(db);
    ASSERT_TRUE((*store)->FinishRun(1, {{0, {0.1, 0.1, 0.3}, 5.0, "success", 40}}).ok());
  }
  auto r = CheckDatabase(db);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->ok()) << r->problems.front();
  EXPECT_EQ(r->checkpoints_verified, 2);
  EXPECT_EQ(r->replay_chunks_verified, 0);
}

TEST(DbMaintenanceTest, CheckReportsACorruptCheckpointBlob) {
  TempDir dir;
  const std::string db = dir.File("bad.db");
  MakeDb(db, 2);
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, "UPDATE checkpoints SET state = zeroblob(5000) WHERE episode = 40", nullptr,
                         nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  auto r = CheckDatabase(db);
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->ok());
  EXPECT_TRUE(r->integrity_ok);
  ASSERT_EQ(r->problems.size(), 1u);
  EXPECT_EQ(r->problems[0], "checkpoint at episode 40 of run 1: its state fails its CRC-32C");
}

TEST(DbMaintenanceTest, CheckOfANonDatabaseFileIsNotOkAndLeavesItAlone) {
  TempDir dir;
  const std::string db = dir.File("junk.db");
  WriteFileBytes(db, std::string(8192, 'j'));
  auto r = CheckDatabase(db);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_FALSE(r->ok());
  EXPECT_NE(r->problems[0].find("file is not a database"), std::string::npos) << r->problems[0];
  EXPECT_EQ(ReadFileBytes(db), std::string(8192, 'j'));
  EXPECT_EQ(CheckDatabase(dir.File("none.db")).status().code(), StatusCode::kNotFound);
}

TEST(DbMaintenanceTest, CheckFindsPageLevelCorruption) {
  TempDir dir;
  const std::string db = dir.File("pages.db");
  MakeDb(db, 2);
  std::string bytes = ReadFileBytes(db);
  ASSERT_GT(bytes.size(), 5u * 4096u);
  // Scribble over the middle of the file (b-tree and overflow pages), keeping page 1 intact.
  for (size_t i = 2 * 4096; i < 4 * 4096; ++i) bytes[i] = static_cast<char>(i * 13);
  WriteFileBytes(db, bytes);
  auto r = CheckDatabase(db);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_FALSE(r->ok());
  EXPECT_FALSE(r->integrity_ok);
}

TEST(DbMaintenanceTest, BackupIsAReadableCopyAndNeverOverwrites) {
  TempDir dir;
  const std::string db = dir.File("src.db");
  MakeDb(db, 2);
  ASSERT_TRUE(BackupDatabase(db, dir.File("copy.db")).ok());
  auto r = ResultReader::Open(dir.File("copy.db"));
  ASSERT_TRUE(r.ok()) << r.status();
  auto cp = (*r)->LatestCheckpoint(1);
  ASSERT_TRUE(cp.ok() && cp->has_value());
  EXPECT_EQ((*cp)->episode, 40);
  Status again = BackupDatabase(db, dir.File("copy.db"));
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists);
  WriteFileBytes(dir.File("junk"), "junk junk junk");
  EXPECT_FALSE(BackupDatabase(dir.File("junk"), dir.File("junk.bak")).ok());
  EXPECT_FALSE(std::filesystem::exists(dir.File("junk.bak")));
}

TEST(DbMaintenanceTest, MigrateOfACurrentDatabaseDoesNothing) {
  TempDir dir;
  const std::string db = dir.File("cur.db");
  MakeDb(db, 1);
  auto m = MigrateDatabase(db);
  ASSERT_TRUE(m.ok()) << m.status();
  EXPECT_EQ(m->from_version, kSchemaVersion);
  EXPECT_EQ(m->to_version, kSchemaVersion);
  EXPECT_EQ(m->backup_path, "");
  EXPECT_EQ(MigrateDatabase(dir.File("missing.db")).status().code(), StatusCode::kNotFound);
  EXPECT_FALSE(std::filesystem::exists(dir.File("missing.db")));
}

}  // namespace
}  // namespace btrl::storage
