#include "storage/result_store.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "storage/result_reader.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"

namespace btrl::storage {
namespace {

using testing::FixtureCheckpoint;
using testing::FixtureReplayRows;
using testing::FixtureState;
using testing::kFixtureRowBytes;
using testing::TempDir;

RunRecord Cell(int64_t sweep, int seed_index, const std::string& method = "bt-sac") {
  return {sweep, "obstacle2d", method, 5, 3, seed_index, 1000 + seed_index,
          "{\"contexts\":1,\"init\":2}"};
}

int64_t Count(const std::string& db, const std::string& sql) {
  auto r = ResultReader::Open(db);
  BTRL_CHECK(r.ok()) << r.status();
  auto t = (*r)->Sql(sql);
  BTRL_CHECK(t.ok()) << t.status();
  return std::get<int64_t>(t->rows.at(0).at(0));
}

void RawExec(const std::string& path, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

class ResultStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("results.db");
    auto s = ResultStore::Open(db_);
    ASSERT_TRUE(s.ok()) << s.status();
    store_ = std::move(*s);
    auto sweep = store_->CreateSweep("table1", "task: \"obstacle2d\"\nmethods: \"bt-sac\"\n");
    ASSERT_TRUE(sweep.ok()) << sweep.status();
    sweep_ = *sweep;
    auto run = store_->FindOrCreateRun(Cell(sweep_, 0));
    ASSERT_TRUE(run.ok()) << run.status();
    run_ = *run;
  }

  std::unique_ptr<ResultReader> Reader() {
    auto r = ResultReader::Open(db_);
    BTRL_CHECK(r.ok()) << r.status();
    return std::move(*r);
  }

  TempDir dir_;
  std::string db_;
  std::unique_ptr<ResultStore> store_;
  int64_t sweep_ = 0, run_ = 0;
};

TEST_F(ResultStoreTest, FindOrCreateRunReturnsTheSameIdForTheSameCell) {
  auto again = store_->FindOrCreateRun(Cell(sweep_, 0));
  ASSERT_TRUE(again.ok()) << again.status();
  EXPECT_EQ(*again, run_);
  auto other = store_->FindOrCreateRun(Cell(sweep_, 1));
  ASSERT_TRUE(other.ok());
  EXPECT_NE(*other, run_);
  auto runs = Reader()->Runs();
  ASSERT_TRUE(runs.ok());
  ASSERT_EQ(runs->size(), 2u);
  EXPECT_EQ((*runs)[0].status, "pending");
  EXPECT_EQ((*runs)[0].record.seeds_json, "{\"contexts\":1,\"init\":2}");
  EXPECT_EQ((*runs)[1].record.seed, 1001);
}

TEST_F(ResultStoreTest, FindOrCreateRunRefusesOtherSeedsForAStoredCell) {
  RunRecord r = Cell(sweep_, 0);
  r.seed = 7;
  auto s = store_->FindOrCreateRun(r);
  EXPECT_EQ(s.status().code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.status().message().find("is stored with seed 1000"), std::string::npos) << s.status();
}

TEST_F(ResultStoreTest, FindOrCreateRunNamesAnUnknownSweep) {
  auto s = store_->FindOrCreateRun(Cell(99, 0));
  EXPECT_EQ(s.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(s.status().message(), "sweep 99 does not exist");
}

TEST_F(ResultStoreTest, SetContextsIsIdempotentAndRefusesOtherValues) {
  const std::vector<std::vector<double>> train = {{0.2, 0.1, 0.4}, {0.35, 0.05, 0.3}};
  ASSERT_TRUE(store_->SetContexts(run_, ContextSetKind::kTraining, train).ok());
  ASSERT_TRUE(store_->SetContexts(run_, ContextSetKind::kTraining, train).ok());
  ASSERT_TRUE(store_->SetContexts(run_, ContextSetKind::kValidation, {{0.1, 0.1, 0.2}}).ok());
  auto moved = train;
  moved[1][2] = 0.3000000001;
  Status s = store_->SetContexts(run_, ContextSetKind::kTraining, moved);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("context 1 is stored as [0.35,0.05,0.3]"), std::string::npos) << s;
  EXPECT_EQ(store_->SetContexts(run_, ContextSetKind::kTraining, {train[0]}).code(),
            StatusCode::kFailedPrecondition);
  auto back = Reader()->Contexts(run_, ContextSetKind::kTraining);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(*back, train);
  EXPECT_EQ(store_->SetContexts(run_, ContextSetKind::kTraining, {{0.1}, {0.1, 0.2}}).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(store_->SetContexts(77, ContextSetKind::kTraining, train).code(), StatusCode::kNotFound);
}

TEST_F(ResultStoreTest, MarkRunStartedCountsAttemptsAndFailedRecordsTheError) {
  ASSERT_TRUE(store_->MarkRunStarted(run_).ok());
  ASSERT_TRUE(store_->MarkRunFailed(run_, "worker lost").ok());
  auto runs = Reader()->Runs({.run = run_});
  ASSERT_TRUE(runs.ok());
  EXPECT_EQ((*runs)[0].status, "failed");
  EXPECT_EQ((*runs)[0].error, "worker lost");
  EXPECT_EQ((*runs)[0].attempts, 1);
  ASSERT_TRUE(store_->MarkRunStarted(run_).ok());
  runs = Reader()->Runs({.run = run_});
  EXPECT_EQ((*runs)[0].status, "running");
  EXPECT_EQ((*runs)[0].attempts, 2);
  EXPECT_EQ((*runs)[0].error, "");
  EXPECT_FALSE((*runs)[0].started_at.empty());
  EXPECT_EQ(store_->MarkRunStarted(12345).code(), StatusCode::kNotFound);
}

TEST_F(ResultStoreTest, CheckpointRoundTripsStateEpisodesCurveAndReplayRows) {
  const CheckpointWrite w = FixtureCheckpoint(-1, 100, 0, 300, 2500);
  ASSERT_TRUE(store_->CommitCheckpoint(run_, w).ok());
  auto cp = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok()) << cp.status();
  ASSERT_TRUE(cp->has_value());
  EXPECT_EQ((*cp)->episode, 100);
  EXPECT_EQ((*cp)->state, w.state);
  EXPECT_EQ((*cp)->replay_rows, 300);
  EXPECT_EQ((*cp)->replay_capacity, 1000000);
  auto rows = store_->ReadReplayRows(run_, 0, 300);
  ASSERT_TRUE(rows.ok()) << rows.status();
  EXPECT_EQ(*rows, w.replay_data);

  auto reader = Reader();
  auto episodes = reader->Episodes({.run = run_});
  ASSERT_TRUE(episodes.ok());
  ASSERT_EQ(episodes->size(), 100u);
  EXPECT_EQ((*episodes)[7].row.outcome, "collision");
  EXPECT_EQ((*episodes)[7].row.episode_return, 107.0);
  EXPECT_EQ((*episodes)[7].row.worker, "worker-0");
  auto curve = reader->Curves({.run = run_});
  ASSERT_TRUE(curve.ok());
  ASSERT_EQ(curve->size(), 6u);  // episodes 0, 20, ..., 100
  EXPECT_EQ((*curve)[5].point.episode, 100);
  EXPECT_EQ((*curve)[5].point.mean_return, 150.0);
  auto same = reader->LatestCheckpoint(run_);
  ASSERT_TRUE(same.ok() && same->has_value());
  EXPECT_EQ((*same)->state, w.state);
}

TEST_F(ResultStoreTest, ReadReplayRowsSlicesAcrossChunks) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 50, 100)).ok());
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 50, 70, 100)).ok());
  auto rows = store_->ReadReplayRows(run_, 30, 101);
  ASSERT_TRUE(rows.ok()) << rows.status();
  EXPECT_EQ(*rows, FixtureReplayRows(30, 71));
  EXPECT_EQ(*store_->ReadReplayRows(run_, 5, 5), "");
  auto beyond = store_->ReadReplayRows(run_, 100, 130);
  EXPECT_EQ(beyond.status().code(), StatusCode::kDataLoss);
  EXPECT_NE(beyond.status().message().find("replay rows [120, 130)"), std::string::npos) << beyond.status();
}

TEST_F(ResultStoreTest, KeepsTheNewestTwoCheckpointsAndPrunesReplayRowsNoneCanHold) {
  // Capacity 100 rows, 40 new rows per checkpoint: row k is dead once 100 newer rows exist.
  int64_t rows = 0;
  for (int e = 20; e <= 200; e += 20) {
    ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(e - 20 == 0 ? -1 : e - 20, e, rows, 40, 64, 100)).ok());
    rows += 40;
  }
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM checkpoints"), 2);
  EXPECT_EQ(Count(db_, "SELECT min(episode) FROM checkpoints"), 180);
  // The checkpoint at 180 holds rows [260, 360): chunks ending at or before 260 are gone.
  EXPECT_EQ(Count(db_, "SELECT min(first_row) FROM replay_log"), 240);
  auto cp = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok() && cp->has_value());
  EXPECT_EQ((*cp)->replay_rows, 400);
  auto live = store_->ReadReplayRows(run_, 300, 400);
  ASSERT_TRUE(live.ok()) << live.status();
  EXPECT_EQ(*live, FixtureReplayRows(300, 100));
  EXPECT_EQ(store_->ReadReplayRows(run_, 0, 10).status().code(), StatusCode::kDataLoss);
  // All 200 episodes and 11 curve points are kept (only checkpoints and replay are pruned).
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM episodes"), 200);
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM curve"), 11);
}

TEST_F(ResultStoreTest, ReplayRowsOverwrittenInTheRingMayBeSkipped) {
  // A flat-SAC run: 150 rows added with capacity 100 before the first checkpoint, so rows
  // [0, 50) are already gone from the ring and the checkpoint carries [50, 150).
  CheckpointWrite w = FixtureCheckpoint(-1, 20, 50, 100, 64, 100);
  ASSERT_TRUE(store_->CommitCheckpoint(run_, w).ok());
  auto cp = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok() && cp->has_value()) << cp.status();
  EXPECT_EQ((*cp)->replay_rows, 150);
}

TEST_F(ResultStoreTest, RefusesCheckpointsThatDoNotContinueTheStoredOneWritingNothing) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 40, 0, 100, 64)).ok());
  const int64_t episodes = Count(db_, "SELECT count(*) FROM episodes");

  Status same = store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 100, 10, 64));
  EXPECT_EQ(same.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(same.message().find("is not newer than the stored one at episode 40"), std::string::npos) << same;

  Status gap = store_->CommitCheckpoint(run_, FixtureCheckpoint(40, 60, 120, 10, 64));
  EXPECT_EQ(gap.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(gap.message().find("replay rows start at 120 but the stored ones end at 100"),
            std::string::npos) << gap;

  Status overlap = store_->CommitCheckpoint(run_, FixtureCheckpoint(40, 60, 90, 10, 64));
  EXPECT_EQ(overlap.code(), StatusCode::kFailedPrecondition) << overlap;

  Status old_episode = store_->CommitCheckpoint(run_, FixtureCheckpoint(30, 60, 100, 10, 64));
  EXPECT_EQ(old_episode.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(old_episode.message().find("episode 30 belongs to an earlier checkpoint"), std::string::npos)
      << old_episode;

  CheckpointWrite future = FixtureCheckpoint(40, 60, 100, 10, 64);
  future.episodes.push_back({60, 0, 1, "success", 1, 1, "w", 1});
  EXPECT_EQ(store_->CommitCheckpoint(run_, future).code(), StatusCode::kInvalidArgument);

  CheckpointWrite ragged = FixtureCheckpoint(40, 60, 100, 10, 64);
  ragged.replay_data.pop_back();
  EXPECT_EQ(store_->CommitCheckpoint(run_, ragged).code(), StatusCode::kInvalidArgument);

  EXPECT_EQ(Count(db_, "SELECT count(*) FROM episodes"), episodes);
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM checkpoints"), 1);
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM replay_log"), 1);
  EXPECT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(40, 60, 100, 10, 64)).ok());
}

TEST_F(ResultStoreTest, CorruptNewestCheckpointFallsBackToThePreviousOne) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 3000)).ok());
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 60, 60, 3000)).ok());
  // Flip bytes inside the newest state blob behind the store's back (bit rot, a bad disk).
  RawExec(db_, "UPDATE checkpoints SET state = CAST(zeroblob(3000) AS BLOB) WHERE episode = 40");
  auto cp = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok()) << cp.status();
  ASSERT_TRUE(cp->has_value());
  EXPECT_EQ((*cp)->episode, 20);
  EXPECT_EQ((*cp)->state, FixtureState(20, 3000));
  EXPECT_EQ((*cp)->replay_rows, 60);
}

TEST_F(ResultStoreTest, CheckpointWithMissingReplayRowsIsNotResumedFrom) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 100)).ok());
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 60, 60, 100)).ok());
  RawExec(db_, "DELETE FROM replay_log WHERE first_row = 60");
  auto cp = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok() && cp->has_value());
  EXPECT_EQ((*cp)->episode, 20);
  RawExec(db_, "DELETE FROM replay_log");
  cp = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok());
  EXPECT_FALSE(cp->has_value());
}

TEST_F(ResultStoreTest, DiscardAfterRollsBackToAnOlderCheckpointSoTheWorkCanBeRedone) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 100)).ok());
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 60, 60, 100)).ok());
  ASSERT_TRUE(store_->DiscardAfter(run_, 20).ok());
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM episodes"), 20);
  EXPECT_EQ(Count(db_, "SELECT max(episode) FROM curve"), 20) << "the checkpoint's own point stays";
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM checkpoints"), 1);
  EXPECT_EQ(Count(db_, "SELECT max(first_row + num_rows) FROM replay_log"), 60);
  // Redoing the work commits the same checkpoint again.
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 60, 60, 100)).ok());
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM episodes"), 40);
  // Nothing to discard after the newest checkpoint.
  ASSERT_TRUE(store_->DiscardAfter(run_, 40).ok());
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM curve"), 3);
  Status s = store_->DiscardAfter(run_, 30);
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("has no checkpoint at episode 30"), std::string::npos) << s;
}

TEST_F(ResultStoreTest, DiscardAfterZeroWithoutACheckpointThereClearsTheRun) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 100)).ok());
  ASSERT_TRUE(store_->DiscardAfter(run_, 0).ok());
  for (const char* t : {"episodes", "curve", "checkpoints", "replay_log"}) {
    EXPECT_EQ(Count(db_, std::string("SELECT count(*) FROM ") + t), 0) << t;
  }
  EXPECT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 100)).ok());
}

TEST_F(ResultStoreTest, FinishRunStoresTheEvaluationAndDropsTheReplayLog) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 100)).ok());
  const std::vector<EvaluationRow> eval = {{0, {0.2, 0.1, 0.4}, 1234.5, "success", 61},
                                           {1, {0.4, 0.2, 0.3}, -80.25, "collision", 12}};
  ASSERT_TRUE(store_->FinishRun(run_, eval).ok());
  auto reader = Reader();
  auto e = reader->Evaluations({.run = run_});
  ASSERT_TRUE(e.ok());
  ASSERT_EQ(e->size(), 2u);
  EXPECT_EQ((*e)[1].row.context, (std::vector<double>{0.4, 0.2, 0.3}));
  EXPECT_EQ((*e)[1].row.outcome, "collision");
  EXPECT_EQ((*reader->Runs({.run = run_}))[0].status, "finished");
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM replay_log"), 0);
  EXPECT_EQ(Count(db_, "SELECT count(*) FROM checkpoints"), 1) << "the final policy is kept";
  auto final_policy = store_->LatestCheckpoint(run_);
  ASSERT_TRUE(final_policy.ok() && final_policy->has_value()) << "its state still verifies";
  EXPECT_EQ((*final_policy)->episode, 20);
  EXPECT_EQ(*store_->RunStatus(run_), "finished");
  EXPECT_EQ(store_->FinishRun(run_, eval).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(store_->MarkRunStarted(run_).code(), StatusCode::kFailedPrecondition);
  EXPECT_EQ(store_->CommitCheckpoint(run_, FixtureCheckpoint(20, 40, 60, 1, 10)).code(),
            StatusCode::kFailedPrecondition);
}

TEST_F(ResultStoreTest, FinishSweepAndRecordWorker) {
  ASSERT_TRUE(store_->RecordWorker("sim-0", "hostA", 100).ok());
  ASSERT_TRUE(store_->RecordWorker("sim-0", "hostA", 101).ok());
  EXPECT_EQ(Count(db_, "SELECT pid FROM workers WHERE name = 'sim-0'"), 101);
  EXPECT_EQ(Count(db_, "SELECT first_seen <= last_seen FROM workers"), 1);
  ASSERT_TRUE(store_->FinishSweep(sweep_).ok());
  auto sweeps = Reader()->Sweeps();
  ASSERT_TRUE(sweeps.ok());
  EXPECT_FALSE((*sweeps)[0].finished_at.empty());
  EXPECT_EQ((*sweeps)[0].config_text, "task: \"obstacle2d\"\nmethods: \"bt-sac\"\n");
  EXPECT_EQ(store_->FinishSweep(5).code(), StatusCode::kNotFound);
}

TEST_F(ResultStoreTest, CommittedRowsSurviveReopening) {
  ASSERT_TRUE(store_->CommitCheckpoint(run_, FixtureCheckpoint(-1, 20, 0, 60, 100)).ok());
  store_.reset();
  auto again = ResultStore::Open(db_);
  ASSERT_TRUE(again.ok());
  auto cp = (*again)->LatestCheckpoint(run_);
  ASSERT_TRUE(cp.ok() && cp->has_value());
  EXPECT_EQ((*cp)->episode, 20);
}

}  // namespace
}  // namespace btrl::storage
