// A writer killed in the middle of CommitCheckpoint: at exact byte offsets of the WAL write
// (torn frames included) and while the WAL is copied into the database file. In every case the
// database opens, passes `btrl db check`, and holds either the previous checkpoint with exactly
// its rows or — once the commit frame is in the WAL — the new one; a resumed run carries on.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "storage/result_store.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"
#include "tests/storage/crash_helpers.h"
#include "tests/storage/crash_vfs.h"

namespace btrl::storage::testing {
namespace {

constexpr int64_t kFirstRows = 1000;
constexpr int64_t kBigRows = 200000;      // 12.2 MB of replay rows in the checkpoint being killed
constexpr size_t kBigState = 2500000;     // a typical serialized trainer state

// In a child: commits the checkpoint at episode 40 through the crash VFS armed as given.
// Writes the WAL size at the commit's sync to `report_fd` when the commit returns. Exit: 0
// committed, kCrashExitCode killed by the VFS, 3 the commit failed.
int CommitArmed(const std::string& db, CrashTarget target, int64_t limit, int report_fd) {
  RegisterCrashVfs();
  OpenOptions options;
  options.vfs = kCrashVfsName;
  auto store = ResultStore::Open(db, options);
  if (!store.ok()) return 4;
  const CheckpointWrite w = FixtureCheckpoint(20, 40, kFirstRows, kBigRows, kBigState);
  ArmCrash(target, limit);
  const Status s = (*store)->CommitCheckpoint(1, w);
  Disarm();
  // The commit's sync is the first one after the payload went out (a new WAL may sync its
  // header first).
  int64_t wal = -1;
  for (const int64_t at : WalBytesAtSyncs()) {
    if (wal < 0 && at > kBigRows * kFixtureRowBytes) wal = at;
  }
  if (report_fd >= 0) (void)!write(report_fd, &wal, sizeof(wal));
  return s.ok() ? 0 : 3;
}

class CheckpointCrashTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = dir_.File("base.db");
    ASSERT_NO_FATAL_FAILURE(MakeFixtureRun(base_, kFirstRows, 256 * 1024, 1000000));
  }
  // A fresh copy of the base database for one crash.
  std::string Copy(const std::string& name) {
    const std::string db = dir_.File(name);
    std::filesystem::copy_file(base_, db);
    return db;
  }
  // The WAL bytes of the episode-40 commit's transaction, measured by a dry run.
  int64_t CommitWalBytes() {
    const std::string db = Copy("dry.db");
    int fds[2];
    BTRL_CHECK(pipe(fds) == 0);
    const int pid = ForkChild([&] { return CommitArmed(db, CrashTarget::kWal, -1, fds[1]); });
    EXPECT_EQ(WaitChild(pid), 0);
    int64_t wal = -1;
    EXPECT_EQ(read(fds[0], &wal, sizeof(wal)), static_cast<ssize_t>(sizeof(wal)));
    close(fds[0]);
    close(fds[1]);
    EXPECT_EQ(ExpectConsistentAfterCrash(db), 40);
    return wal;
  }
  // Kills a child at `limit` bytes of `target` and returns the episode the database resumes at.
  int CrashAt(const std::string& name, CrashTarget target, int64_t limit, int expected_exit) {
    const std::string db = Copy(name);
    const int pid = ForkChild([&] { return CommitArmed(db, target, limit, -1); });
    EXPECT_EQ(WaitChild(pid), expected_exit) << name << " limit " << limit;
    const int episode = ExpectConsistentAfterCrash(db);
    // Resume: roll back to the checkpoint and redo the next one.
    auto store = ResultStore::Open(db);
    EXPECT_TRUE(store.ok());
    auto cp = (*store)->LatestCheckpoint(1);
    EXPECT_TRUE((*store)->DiscardAfter(1, episode).ok());
    EXPECT_TRUE((*store)->CommitCheckpoint(1, FixtureCheckpoint(episode, episode + 20, (*cp)->replay_rows, 10, 100)).ok())
        << name;
    return episode;
  }

  TempDir dir_;
  std::string base_;
};

TEST_F(CheckpointCrashTest, KilledWhileWritingTheWalKeepsThePreviousCheckpoint) {
  const int64_t wal = CommitWalBytes();
  // The transaction is the replay chunk, the state and the rows: more than their payload.
  ASSERT_GT(wal, kBigRows * kFixtureRowBytes + static_cast<int64_t>(kBigState));
  const int64_t frame = 4096 + 24;  // a WAL frame: header + page
  const int64_t limits[] = {0, 1, frame, frame + 100, wal / 3, wal / 2, wal - frame, wal - 1000, wal - 1};
  int i = 0;
  for (const int64_t limit : limits) {
    SCOPED_TRACE("crash after " + std::to_string(limit) + " of " + std::to_string(wal) + " WAL bytes");
    EXPECT_EQ(CrashAt("wal" + std::to_string(i++) + ".db", CrashTarget::kWal, limit, kCrashExitCode), 20);
  }
}

TEST_F(CheckpointCrashTest, KilledAtTheCommitSyncKeepsTheNewCheckpoint) {
  // Every frame, the commit frame included, is written but not yet synced: a process crash does
  // not lose the OS page cache, so the commit stands.
  EXPECT_EQ(CrashAt("at_sync.db", CrashTarget::kWalSync, kBigRows * kFixtureRowBytes, kCrashExitCode), 40);
}

TEST_F(CheckpointCrashTest, KilledWhileCopyingTheWalIntoTheDatabaseKeepsTheNewCheckpoint) {
  for (const int64_t limit : {int64_t{0}, int64_t{4096}, int64_t{3} << 20, int64_t{10} << 20}) {
    SCOPED_TRACE("crash after " + std::to_string(limit) + " bytes of WAL checkpointing");
    EXPECT_EQ(CrashAt("ckpt" + std::to_string(limit) + ".db", CrashTarget::kMainDb, limit, kCrashExitCode), 40);
  }
}

}  // namespace
}  // namespace btrl::storage::testing
