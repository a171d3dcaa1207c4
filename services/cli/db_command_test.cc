// `btrl db check | backup | migrate` end to end (in process).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "services/cli/commands.h"
#include "storage/result_store.h"
#include "storage/schema.h"
#include "storage/testing/capture.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"

namespace btrl::cli {
namespace {

using storage::testing::FixtureCheckpoint;
using storage::testing::ReadFileBytes;
using storage::testing::TempDir;
using storage::testing::WriteFileBytes;

using Output = storage::testing::CapturedRun;

Output Db(const std::vector<std::string>& args) {
  return storage::testing::RunCapturing([&] { return DbCommand(args); });
}

class DbCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("results.db");
    auto store = storage::ResultStore::Open(db_);
    ASSERT_TRUE(store.ok()) << store.status();
    const int64_t sweep = *(*store)->CreateSweep("s", "");
    const int64_t run = *(*store)->FindOrCreateRun({sweep, "obstacle2d", "bt-sac", 5, 3, 0, 0, "{}"});
    ASSERT_TRUE((*store)->CommitCheckpoint(run, FixtureCheckpoint(-1, 20, 0, 100, 1000)).ok());
  }
  TempDir dir_;
  std::string db_;
};

TEST_F(DbCommandTest, CheckOfAHealthyDatabaseSaysOkAndExitsZero) {
  Output o = Db({"check", "--db", db_});
  EXPECT_EQ(o.code, 0) << o.out << o.err;
  EXPECT_NE(o.out.find("integrity:      ok\n"), std::string::npos) << o.out;
  const std::string v = std::to_string(storage::kSchemaVersion);
  EXPECT_NE(o.out.find("schema version: " + v + " (this btrl: " + v + ")\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("episodes 20"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("checkpoints:    1 verified\n"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("status:         ok\n"), std::string::npos) << o.out;
}

TEST_F(DbCommandTest, CheckOfANonDatabaseOrANewerVersionExitsOne) {
  const std::string junk = dir_.File("junk.db");
  WriteFileBytes(junk, std::string(6000, 'q'));
  Output o = Db({"check", "--db", junk});
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.out.find("problem:        " + junk + " is not a btrl results database: file is not a database"),
            std::string::npos) << o.out;
  EXPECT_NE(o.out.find("status:         NOT OK\n"), std::string::npos) << o.out;
  EXPECT_EQ(ReadFileBytes(junk), std::string(6000, 'q'));

  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db_.c_str(), &h), SQLITE_OK);
  const std::string newer_version = std::to_string(storage::kSchemaVersion + 1);
  const std::string current = std::to_string(storage::kSchemaVersion);
  ASSERT_EQ(sqlite3_exec(h, ("PRAGMA user_version = " + newer_version).c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  Output newer = Db({"check", "--db", db_});
  EXPECT_EQ(newer.code, 1);
  EXPECT_NE(newer.out.find("integrity:      ok\n"), std::string::npos) << newer.out;
  EXPECT_NE(newer.out.find("schema version " + newer_version + " is newer than this btrl (" + current + ")"),
            std::string::npos) << newer.out;
  EXPECT_EQ(Db({"check", "--db", dir_.File("none.db")}).code, 2);
}

TEST_F(DbCommandTest, BackupWritesAConsistentCopyThatChecksOk) {
  const std::string copy = dir_.File("copy.db");
  Output o = Db({"backup", "--db", db_, "--to", copy});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out.rfind("backed up " + db_ + " to " + copy, 0), 0u) << o.out;
  EXPECT_EQ(Db({"check", "--db", copy}).code, 0);
  Output again = Db({"backup", "--db", db_, "--to", copy});
  EXPECT_EQ(again.code, 2);
  EXPECT_EQ(again.err, "btrl db backup: error: " + copy + " already exists\n");
  EXPECT_EQ(Db({"backup", "--db", db_}).code, 2);
}

TEST_F(DbCommandTest, MigrateSaysWhenThereIsNothingToDoAndRefusesNewerVersionsUntouched) {
  Output o = Db({"migrate", "--db", db_});
  ASSERT_EQ(o.code, 0) << o.err;
  const std::string current = std::to_string(storage::kSchemaVersion);
  const std::string newer_version = std::to_string(storage::kSchemaVersion + 1);
  EXPECT_EQ(o.out, db_ + ": schema version " + current + " is current; nothing to migrate\n");
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db_.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, ("PRAGMA user_version = " + newer_version).c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  const std::string before = ReadFileBytes(db_);
  Output newer = Db({"migrate", "--db", db_});
  EXPECT_EQ(newer.code, 1);
  EXPECT_EQ(newer.err, "btrl db migrate: error: " + db_ +
                           ": schema version " + newer_version + " is newer than this btrl (" + current +
                           "); use a newer btrl\n");
  EXPECT_EQ(ReadFileBytes(db_), before);
  EXPECT_EQ(Db({"migrate", "--db", dir_.File("missing.db")}).code, 2);
  EXPECT_FALSE(std::filesystem::exists(dir_.File("missing.db")));
}

TEST_F(DbCommandTest, MigrateOfAnOlderDatabaseTakesABackupAndSaysWhere) {
  const std::string old = dir_.File("old.db");
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(old.c_str(), &h), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(h, ("CREATE TABLE notes (t); PRAGMA application_id = " +
                             std::to_string(storage::kApplicationId)).c_str(), nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(h);
  Output o = Db({"migrate", "--db", old});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, old + ": migrated schema version 0 -> " + std::to_string(storage::kSchemaVersion) + " (backup: " + old +
                       ".v0.bak)\n");
  EXPECT_TRUE(std::filesystem::exists(old + ".v0.bak"));
  EXPECT_EQ(Db({"check", "--db", old}).code, 0);
}

TEST_F(DbCommandTest, UnknownActionIsBadInput) {
  Output o = Db({"vacuum", "--db", db_});
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "btrl db: error: unknown action 'vacuum' (check | backup | migrate)\n");
}

}  // namespace
}  // namespace btrl::cli
