// Readers while a writer commits checkpoints in another process: an in-process ResultReader in a
// tight loop and the real `btrl query` command. No reader ever fails, sees a torn checkpoint (a
// state that does not match its checksum and its fixture contents) or rows of a half-committed
// checkpoint, and the writer never fails (no SQLITE_BUSY).
#include <gtest/gtest.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>

#include "storage/crc32c.h"
#include "storage/result_reader.h"
#include "storage/result_store.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"
#include "tests/storage/crash_helpers.h"

namespace btrl::storage::testing {
namespace {

constexpr int64_t kRowsPerCheckpoint = 300;
constexpr size_t kState = 256 * 1024;

constexpr int kCheckpoints = 25;

// In a child: commits kCheckpoints checkpoints, after each one waiting (up to 30 s) until the
// reader has read the database since, so reads interleave with writes however fast either side
// runs. Exit 0 if every commit succeeded.
int Write(const std::string& db, int ack_fd) {
  auto store = ResultStore::Open(db);
  if (!store.ok()) return 4;
  int episode = 20;
  int64_t rows = kRowsPerCheckpoint;
  for (int k = 0; k < kCheckpoints; ++k) {
    const Status s =
        (*store)->CommitCheckpoint(1, FixtureCheckpoint(episode, episode + 20, rows, kRowsPerCheckpoint, kState));
    if (!s.ok()) {
      std::fprintf(stderr, "writer: %s\n", s.ToString().c_str());
      return 3;
    }
    episode += 20;
    rows += kRowsPerCheckpoint;
    pollfd pfd{ack_fd, POLLIN, 0};
    char b;
    if (poll(&pfd, 1, 30000) != 1 || read(ack_fd, &b, 1) != 1) return 5;
  }
  return 0;
}

// Runs `btrl query runs --db db --format json`; its exit code, and its stdout in *out.
int BtrlQuery(const std::string& db, std::string* out) {
  const std::string cmd = std::string(BTRL_BINARY) + " query runs --format json --db '" + db + "' 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return -1;
  std::array<char, 4096> buf;
  out->clear();
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out->append(buf.data(), n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(ReaderWhileWritingTest, ReadersNeverSeeTornCheckpointsAndNeverStopTheWriter) {
  TempDir dir;
  const std::string db = dir.File("live.db");
  ASSERT_NO_FATAL_FAILURE(MakeFixtureRun(db, kRowsPerCheckpoint, kState, 1000000));
  int ack[2];
  ASSERT_EQ(pipe(ack), 0);
  const int pid = ForkChild([&] { return Write(db, ack[0]); });

  auto reader = ResultReader::Open(db);
  ASSERT_TRUE(reader.ok()) << reader.status();
  int reads = 0, queries = 0, last_episode = 0;
  int64_t acked = 20;  // MakeFixtureRun's checkpoint
  auto next_query = std::chrono::steady_clock::now();
  std::optional<int> writer_exit;
  while (!(writer_exit = PollChild(pid)).has_value() || reads == 0) {
    // Every checkpoint in one snapshot: each state matches its length, CRC and fixture bytes.
    auto all = (*reader)->Sql("SELECT episode, state_bytes, state_crc32c, state FROM checkpoints WHERE run_id = 1");
    ASSERT_TRUE(all.ok()) << all.status();
    ASSERT_FALSE(all->rows.empty());
    for (const auto& row : all->rows) {
      const int episode = static_cast<int>(std::get<int64_t>(row[0]));
      const std::string& state = std::get<BlobCell>(row[3]).bytes;
      ASSERT_EQ(static_cast<int64_t>(state.size()), std::get<int64_t>(row[1])) << "torn state at " << episode;
      ASSERT_EQ(Crc32c(state), static_cast<uint32_t>(std::get<int64_t>(row[2]))) << "torn state at " << episode;
      ASSERT_EQ(state, FixtureState(episode, kState));
    }
    // The episode rows, curve points and replay rows agree with the newest checkpoint.
    auto agree = (*reader)->Sql(
        "SELECT (SELECT max(episode) FROM checkpoints WHERE run_id = 1), "
        "(SELECT count(*) FROM episodes WHERE run_id = 1), (SELECT max(episode) FROM curve WHERE run_id = 1), "
        "(SELECT max(replay_rows) FROM checkpoints WHERE run_id = 1), "
        "(SELECT sum(num_rows) FROM replay_log WHERE run_id = 1)");
    ASSERT_TRUE(agree.ok()) << agree.status();
    const auto& a = agree->rows[0];
    const int64_t newest = std::get<int64_t>(a[0]);
    ASSERT_EQ(std::get<int64_t>(a[1]), newest);
    ASSERT_EQ(std::get<int64_t>(a[2]), newest);
    ASSERT_EQ(std::get<int64_t>(a[3]), std::get<int64_t>(a[4]));
    ASSERT_GE(newest, last_episode) << "a checkpoint went back in time";
    last_episode = static_cast<int>(newest);
    // The typed API: the verified newest checkpoint and its replay rows.
    auto cp = (*reader)->LatestCheckpoint(1);
    ASSERT_TRUE(cp.ok()) << cp.status();
    ASSERT_TRUE(cp->has_value());
    ASSERT_GE((*cp)->episode, last_episode);
    const int64_t from = std::max<int64_t>(0, (*cp)->replay_rows - 10 * kRowsPerCheckpoint);
    auto rows = (*reader)->ReadReplayRows(1, from, (*cp)->replay_rows);
    ASSERT_TRUE(rows.ok()) << rows.status();
    ASSERT_TRUE(*rows == FixtureReplayRows(from, (*cp)->replay_rows - from));
    ++reads;
    if (newest > acked) {  // the writer may go on
      acked = newest;
      const char b = 1;
      ASSERT_EQ(write(ack[1], &b, 1), 1);
    }
    if (std::chrono::steady_clock::now() >= next_query || reads % 10 == 0) {
      std::string out;
      ASSERT_EQ(BtrlQuery(db, &out), 0) << out;
      ASSERT_EQ(out.rfind("[\n  {\"run_id\": 1,", 0), 0u) << out;
      ++queries;
      next_query = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
    }
  }
  EXPECT_EQ(*writer_exit, 0) << "the writer failed";
  EXPECT_EQ(last_episode, 20 + 20 * kCheckpoints) << "every checkpoint was seen";
  EXPECT_GE(reads, kCheckpoints) << "at least one read after each commit";
  EXPECT_GE(queries, 2);
  std::printf("%d reader loops and %d `btrl query` runs while the writer reached episode %d\n", reads,
              queries, last_episode);
}

}  // namespace
}  // namespace btrl::storage::testing
