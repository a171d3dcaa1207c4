// SIGKILL from outside at arbitrary moments while a writer commits checkpoints carrying a full
// 1e6-transition replay chunk (61 MB) and a 2.5 MB state: after each kill the database passes
// `btrl db check`, the newest checkpoint verifies with exactly its replay and episode rows, and
// the next writer resumes from it. Heavy: about 60 MB is written per checkpoint.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "storage/result_store.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"
#include "tests/storage/crash_helpers.h"

namespace btrl::storage::testing {
namespace {

constexpr int64_t kCapacity = 1000000;
constexpr size_t kState = 2500000;

// In a child: resumes run 1 from its newest checkpoint and commits full-buffer checkpoints until
// killed, writing one byte to `fd` just before each commit starts.
int WriteUntilKilled(const std::string& db, int fd) {
  auto store = ResultStore::Open(db);
  if (!store.ok()) return 4;
  while (true) {
    auto cp = (*store)->LatestCheckpoint(1);
    if (!cp.ok() || !cp->has_value()) return 5;
    const int e = (**cp).episode;
    if (!(*store)->DiscardAfter(1, e).ok()) return 6;
    const CheckpointWrite w = FixtureCheckpoint(e, e + 20, (**cp).replay_rows, kCapacity, kState, kCapacity);
    const char go = 'c';
    if (write(fd, &go, 1) != 1) return 7;
    if (!(*store)->CommitCheckpoint(1, w).ok()) return 8;
  }
}

TEST(KillDuringCheckpointTest, EveryKillLeavesTheNewestCommittedCheckpointResumable) {
  TempDir dir;
  const std::string db = dir.File("kill.db");
  ASSERT_NO_FATAL_FAILURE(MakeFixtureRun(db, 1000, kState, kCapacity));
  int episode = 20, mid_commit = 0;
  // Kill at these delays after a commit begins: some land inside it, some after it.
  for (const int delay_ms : {5, 120, 40, 400, 250, 900}) {
    SCOPED_TRACE("kill " + std::to_string(delay_ms) + " ms into a commit");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const int pid = ForkChild([&] { return WriteUntilKilled(db, fds[1]); });
    close(fds[1]);
    char go = 0;
    ASSERT_EQ(read(fds[0], &go, 1), 1) << "the writer started a commit";
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    kill(pid, SIGKILL);
    EXPECT_EQ(WaitChild(pid), -SIGKILL);
    close(fds[0]);
    const int now = ExpectConsistentAfterCrash(db);
    ASSERT_GE(now, episode) << "a committed checkpoint was lost";
    if (now == episode) ++mid_commit;
    episode = now;
  }
  std::printf("kills that landed inside a commit: %d of 6; resumed up to episode %d\n", mid_commit, episode);
}

}  // namespace
}  // namespace btrl::storage::testing
