#include "tests/storage/crash_helpers.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include "services/cli/commands.h"
#include "storage/result_reader.h"
#include "storage/result_store.h"
#include "storage/testing/capture.h"
#include "storage/testing/checkpoint_fixture.h"

namespace btrl::storage::testing {

int ForkChild(const std::function<int()>& body) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  BTRL_CHECK(pid >= 0) << "fork";
  if (pid == 0) _exit(body());
  return pid;
}

namespace {
int Decode(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return WIFSIGNALED(status) ? -WTERMSIG(status) : -1000;
}
}  // namespace

int WaitChild(int pid) {
  int status = 0;
  BTRL_CHECK(waitpid(pid, &status, 0) == pid);
  return Decode(status);
}

std::optional<int> PollChild(int pid) {
  int status = 0;
  const pid_t r = waitpid(pid, &status, WNOHANG);
  BTRL_CHECK(r >= 0) << "waitpid";
  if (r == 0) return std::nullopt;
  return Decode(status);
}

void MakeFixtureRun(const std::string& db, int64_t first_rows, size_t state_bytes, int64_t capacity) {
  auto store = ResultStore::Open(db);
  ASSERT_TRUE(store.ok()) << store.status();
  const int64_t sweep = *(*store)->CreateSweep("fixture", "");
  ASSERT_EQ(*(*store)->FindOrCreateRun({sweep, "obstacle2d", "bt-sac", 5, 3, 0, 0, "{}"}), 1);
  ASSERT_TRUE((*store)->CommitCheckpoint(1, FixtureCheckpoint(-1, 20, 0, first_rows, state_bytes, capacity)).ok());
}

namespace {

void Consistent(const std::string& db, int* episode_out) {
  // The same code path as `btrl db check --db <db>`: exit 0 only when everything checks out.
  const CapturedRun check = RunCapturing([&] { return cli::DbCommand({"check", "--db", db}); });
  ASSERT_EQ(check.code, 0) << check.out << check.err;

  auto store = ResultStore::Open(db);
  ASSERT_TRUE(store.ok()) << store.status();
  auto cp = (*store)->LatestCheckpoint(1);
  ASSERT_TRUE(cp.ok()) << cp.status();
  ASSERT_TRUE(cp->has_value()) << "the checkpoint before the crash must survive";
  const StoredCheckpoint& c = **cp;
  EXPECT_EQ(c.state, FixtureState(c.episode, c.state.size())) << "checkpoint " << c.episode;
  const int64_t lo = std::max<int64_t>(0, c.replay_rows - c.replay_capacity);
  auto rows = (*store)->ReadReplayRows(1, lo, c.replay_rows);
  ASSERT_TRUE(rows.ok()) << rows.status();
  EXPECT_TRUE(*rows == FixtureReplayRows(lo, c.replay_rows - lo)) << "replay rows of checkpoint " << c.episode;
  store->reset();

  auto reader = ResultReader::Open(db);
  ASSERT_TRUE(reader.ok()) << reader.status();
  auto t = (*reader)->Sql("SELECT (SELECT count(*) FROM episodes WHERE run_id = 1), "
                          "(SELECT max(episode) FROM curve WHERE run_id = 1), "
                          "(SELECT max(first_row + num_rows) FROM replay_log WHERE run_id = 1)");
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(std::get<int64_t>(t->rows[0][0]), c.episode) << "episode rows match the checkpoint";
  EXPECT_EQ(std::get<int64_t>(t->rows[0][1]), c.episode) << "curve points match the checkpoint";
  EXPECT_EQ(std::get<int64_t>(t->rows[0][2]), c.replay_rows) << "no replay rows beyond the checkpoint";
  *episode_out = c.episode;
}

}  // namespace

int ExpectConsistentAfterCrash(const std::string& db) {
  int episode = -1;
  Consistent(db, &episode);
  return episode;
}

}  // namespace btrl::storage::testing
