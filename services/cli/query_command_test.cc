// `btrl query` and `btrl sql` end to end (in process): formats, filters and every refusal.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <filesystem>

#include "services/cli/commands.h"
#include "storage/result_store.h"
#include "storage/schema.h"
#include "storage/testing/capture.h"
#include "storage/testing/temp_dir.h"

namespace btrl::cli {
namespace {

using storage::testing::ReadFileBytes;
using storage::testing::TempDir;
using storage::testing::WriteFileBytes;

using Output = storage::testing::CapturedRun;

Output Invoke(int (*command)(const std::vector<std::string>&), const std::vector<std::string>& args) {
  return storage::testing::RunCapturing([&] { return command(args); });
}

// Sweep 1: bt-sac with 5 contexts, seeds 0 and 1 finished (validation means 25 and 35, one and
// three collisions); flat sac with 1 context, seed 0, still running.
class QueryCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("results.db");
    auto store = storage::ResultStore::Open(db_);
    ASSERT_TRUE(store.ok()) << store.status();
    storage::ResultStore& s = **store;
    const int64_t sweep = *s.CreateSweep("table1", "task: \"obstacle2d\"\nmethods: [\"bt-sac\", \"sac\"]\n");
    for (int seed = 0; seed < 2; ++seed) {
      const int64_t run = *s.FindOrCreateRun({sweep, "obstacle2d", "bt-sac", 5, 3, seed, seed, "{}"});
      storage::CheckpointWrite w;
      w.episode = 20;
      w.state = "state";
      w.replay_capacity = 10;
      w.curve = {{0, 10.0 + seed, 2, 0}, {20, 100.5 + seed, 1, 1}};
      ASSERT_TRUE(s.CommitCheckpoint(run, w).ok());
      const double base = seed == 0 ? 20 : 30;
      ASSERT_TRUE(s.FinishRun(run, {{0, {0.2, 0.1, 0.4}, base, "collision", 30},
                                    {1, {0.3, 0.2, 0.5}, base + 10, seed == 0 ? "success" : "collision", 61}})
                      .ok());
    }
    const int64_t sac = *s.FindOrCreateRun({sweep, "obstacle2d", "sac", 1, 3, 0, 0, "{}"});
    ASSERT_TRUE(s.MarkRunStarted(sac).ok());
  }

  TempDir dir_;
  std::string db_;
};

TEST_F(QueryCommandTest, AggregatesAsMarkdownArePasteableAsTable1) {
  Output o = Invoke(QueryCommand, {"aggregates", "--db", db_, "--format", "markdown"});
  ASSERT_EQ(o.code, 0) << o.err;
  // std over seeds of (25, 35) = 7.07107; of collisions (1, 2) = 0.707107.
  EXPECT_EQ(o.out,
            "| sweep_id | task | method | num_contexts | num_actions | n_seeds | mean_return | "
            "std_return | mean_collisions | std_collisions |\n"
            "| ---: | --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n"
            "| 1 | obstacle2d | bt-sac | 5 | 3 | 2 | 30 | 7.07107 | 1.5 | 0.707107 |\n");
  EXPECT_EQ(o.err, "");
}

TEST_F(QueryCommandTest, RunsAsATableAreAlignedAndFiltered) {
  Output all = Invoke(QueryCommand, {"runs", "--db", db_});
  ASSERT_EQ(all.code, 0) << all.err;
  EXPECT_EQ(all.out.rfind("run_id  sweep_id  task        method  num_contexts", 0), 0u) << all.out;
  EXPECT_EQ(std::count(all.out.begin(), all.out.end(), '\n'), 2 + 3);
  Output sac = Invoke(QueryCommand, {"runs", "--db", db_, "--method", "sac", "--contexts", "1", "--format", "csv"});
  ASSERT_EQ(sac.code, 0) << sac.err;
  EXPECT_NE(sac.out.find("\n3,1,obstacle2d,sac,1,3,0,0,running,1,0,,"), std::string::npos) << sac.out;
  EXPECT_EQ(std::count(sac.out.begin(), sac.out.end(), '\n'), 2);
}

TEST_F(QueryCommandTest, CurvesAsCsvCarryTheRunColumnsAndExactReals) {
  Output o = Invoke(QueryCommand, {"curves", "--db", db_, "--seed", "1", "--format", "csv"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out,
            "run_id,sweep_id,task,method,num_contexts,num_actions,seed_index,episode,mean_return,"
            "collisions,successes\n"
            "2,1,obstacle2d,bt-sac,5,3,1,0,11,2,0\n"
            "2,1,obstacle2d,bt-sac,5,3,1,20,101.5,1,1\n");
}

TEST_F(QueryCommandTest, EvalsAsJsonAreOneArrayWithTheContexts) {
  Output o = Invoke(QueryCommand, {"evals", "--db", db_, "--run", "1", "--format", "json"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out.rfind("[\n  {\"run_id\": 1, ", 0), 0u) << o.out;
  EXPECT_NE(o.out.find("\"context\": \"[0.3,0.2,0.5]\", \"episode_return\": 30, \"outcome\": \"success\""),
            std::string::npos) << o.out;
  EXPECT_EQ(o.out.substr(o.out.size() - 4), "}\n]\n");
  EXPECT_EQ(std::count(o.out.begin(), o.out.end(), '\n'), 2 + 2) << "one object per line";
}

TEST_F(QueryCommandTest, ConfigPrintsTheSweepConfigVerbatim) {
  Output o = Invoke(QueryCommand, {"config", "--db", db_, "--sweep", "1"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "task: \"obstacle2d\"\nmethods: [\"bt-sac\", \"sac\"]\n");
}

TEST_F(QueryCommandTest, UnknownRunOrSweepFailsNamingIt) {
  Output o = Invoke(QueryCommand, {"curves", "--db", db_, "--run", "99"});
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_EQ(o.err, "btrl query: error: run 99 does not exist\n");
  Output s = Invoke(QueryCommand, {"config", "--db", db_, "--sweep", "7"});
  EXPECT_EQ(s.code, 2);
  EXPECT_EQ(s.err, "btrl query: error: sweep 7 does not exist\n");
}

TEST_F(QueryCommandTest, BadFlagsKindsAndFormatsAreBadInput) {
  EXPECT_EQ(Invoke(QueryCommand, {"runs", "--db", db_, "--format", "xml"}).code, 2);
  EXPECT_EQ(Invoke(QueryCommand, {"tables", "--db", db_}).code, 2);
  EXPECT_EQ(Invoke(QueryCommand, {"--db", db_}).code, 2);
  EXPECT_EQ(Invoke(QueryCommand, {"runs", "--contexts", "five"}).code, 2);
  Output agg = Invoke(QueryCommand, {"aggregates", "--db", db_, "--seed", "0"});
  EXPECT_EQ(agg.code, 2);
  EXPECT_NE(agg.err.find("--seed and --run do not apply"), std::string::npos) << agg.err;
}

TEST_F(QueryCommandTest, MissingDatabaseIsNotCreated) {
  const std::string missing = dir_.File("nope.db");
  Output o = Invoke(QueryCommand, {"runs", "--db", missing});
  EXPECT_EQ(o.code, 2);
  EXPECT_EQ(o.err, "btrl query: error: " + missing + " does not exist\n");
  EXPECT_FALSE(std::filesystem::exists(missing));
  EXPECT_EQ(Invoke(SqlCommand, {"--db", missing, "SELECT 1"}).code, 2);
  EXPECT_FALSE(std::filesystem::exists(missing));
}

TEST_F(QueryCommandTest, NewerSchemaVersionIsRefusedWithWhatToDoAndLeftUntouched) {
  sqlite3* h = nullptr;
  ASSERT_EQ(sqlite3_open(db_.c_str(), &h), SQLITE_OK);
  const std::string newer = std::to_string(storage::kSchemaVersion + 1);
  ASSERT_EQ(sqlite3_exec(h, ("PRAGMA user_version = " + newer).c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(h);
  const std::string before = ReadFileBytes(db_);
  Output o = Invoke(QueryCommand, {"runs", "--db", db_});
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(o.err, "btrl query: error: " + db_ + ": schema version " + newer + " is newer than this btrl (" +
                       std::to_string(storage::kSchemaVersion) + "); use a newer btrl\n");
  EXPECT_EQ(Invoke(SqlCommand, {"--db", db_, "SELECT 1"}).code, 1);
  EXPECT_EQ(ReadFileBytes(db_), before);
}

TEST_F(QueryCommandTest, CorruptFileIsRefusedClearlyAndLeftUntouched) {
  const std::string junk = dir_.File("junk.db");
  WriteFileBytes(junk, std::string(5000, 'z'));
  Output o = Invoke(QueryCommand, {"runs", "--db", junk});
  EXPECT_EQ(o.code, 1);
  EXPECT_EQ(o.err, "btrl query: error: " + junk +
                       " is not a btrl results database: file is not a database\n");
  EXPECT_EQ(ReadFileBytes(junk), std::string(5000, 'z'));
}

TEST_F(QueryCommandTest, SqlRunsReadOnlyStatementsInAnyFormat) {
  Output o = Invoke(SqlCommand, {"--db", db_, "--format", "csv",
                              "SELECT method, count(*) AS n FROM runs GROUP BY method ORDER BY method"});
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "method,n\nbt-sac,2\nsac,1\n");
  Output view = Invoke(SqlCommand, {"--db", db_, "--format", "csv",
                                 "SELECT run_id, mean_return, collisions FROM run_validation ORDER BY run_id"});
  EXPECT_EQ(view.out, "run_id,mean_return,collisions\n1,25,1\n2,35,2\n");
}

TEST_F(QueryCommandTest, SqlRefusesWritesLeavingTheDatabaseUntouched) {
  const std::string before = ReadFileBytes(db_);
  Output o = Invoke(SqlCommand, {"--db", db_, "DELETE FROM runs"});
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.err.find("only read-only statements are allowed"), std::string::npos) << o.err;
  EXPECT_EQ(Invoke(SqlCommand, {"--db", db_, "SELECT 1; DROP TABLE runs"}).code, 2);
  EXPECT_EQ(Invoke(SqlCommand, {"--db", db_}).code, 2);
  EXPECT_EQ(ReadFileBytes(db_), before);
}

}  // namespace
}  // namespace btrl::cli
