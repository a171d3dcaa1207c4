#include "storage/result_reader.h"

#include <gtest/gtest.h>

#include "storage/result_store.h"
#include "storage/testing/checkpoint_fixture.h"
#include "storage/testing/temp_dir.h"

namespace btrl::storage {
namespace {

using testing::FixtureCheckpoint;
using testing::ReadFileBytes;
using testing::TempDir;

// Two sweeps; sweep 1 has bt-sac and sac runs at 1 and 5 contexts, two seeds each.
class ResultReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("r.db");
    auto s = ResultStore::Open(db_);
    ASSERT_TRUE(s.ok()) << s.status();
    store_ = std::move(*s);
    sweep_ = *store_->CreateSweep("table1", "task: \"obstacle2d\"");
    other_sweep_ = *store_->CreateSweep("fig4b", "task: \"obstacle2d-forbidden\"");
    for (const char* method : {"bt-sac", "sac"}) {
      for (int n : {1, 5}) {
        for (int seed = 0; seed < 2; ++seed) {
          auto run = store_->FindOrCreateRun({sweep_, "obstacle2d", method, n, 3, seed, seed, "{}"});
          ASSERT_TRUE(run.ok()) << run.status();
          ASSERT_TRUE(store_->CommitCheckpoint(*run, FixtureCheckpoint(-1, 20, 0, 10, 32)).ok());
        }
      }
    }
    ASSERT_TRUE(store_->FindOrCreateRun({other_sweep_, "obstacle2d-forbidden", "bt-sac", 20, 6, 0, 0, "{}"}).ok());
    auto r = ResultReader::Open(db_);
    ASSERT_TRUE(r.ok()) << r.status();
    reader_ = std::move(*r);
  }

  TempDir dir_;
  std::string db_;
  std::unique_ptr<ResultStore> store_;
  std::unique_ptr<ResultReader> reader_;
  int64_t sweep_ = 0, other_sweep_ = 0;
};

TEST_F(ResultReaderTest, RunsAreFilteredByEveryFieldAndOrderedByCell) {
  auto all = reader_->Runs();
  ASSERT_TRUE(all.ok()) << all.status();
  EXPECT_EQ(all->size(), 9u);
  auto sac5 = reader_->Runs({.sweep = sweep_, .method = "sac", .num_contexts = 5});
  ASSERT_TRUE(sac5.ok());
  ASSERT_EQ(sac5->size(), 2u);
  EXPECT_EQ((*sac5)[0].record.seed_index, 0);
  EXPECT_EQ((*sac5)[1].record.seed_index, 1);
  EXPECT_EQ((*sac5)[0].episodes, 20);
  EXPECT_EQ((*sac5)[0].last_checkpoint, 20);
  auto k6 = reader_->Runs({.num_actions = 6});
  ASSERT_EQ(k6->size(), 1u);
  EXPECT_EQ((*k6)[0].record.task, "obstacle2d-forbidden");
  EXPECT_FALSE((*k6)[0].last_checkpoint.has_value());
  EXPECT_TRUE(reader_->Runs({.task = "pivoting-sim"})->empty());
}

TEST_F(ResultReaderTest, CurvesEpisodesAndSweepsFollowTheRunFilter) {
  auto curves = reader_->Curves({.method = "bt-sac", .num_contexts = 1, .seed_index = 1});
  ASSERT_TRUE(curves.ok());
  ASSERT_EQ(curves->size(), 2u);  // episodes 0 and 20
  EXPECT_EQ((*curves)[1].point.episode, 20);
  auto episodes = reader_->Episodes({.method = "sac"});
  ASSERT_TRUE(episodes.ok());
  EXPECT_EQ(episodes->size(), 4u * 20u);
  auto sweeps = reader_->Sweeps({.task = "obstacle2d-forbidden"});
  ASSERT_TRUE(sweeps.ok());
  ASSERT_EQ(sweeps->size(), 1u);
  EXPECT_EQ((*sweeps)[0].name, "fig4b");
  EXPECT_EQ((*sweeps)[0].runs, 1);
  EXPECT_EQ((*reader_->Sweeps())[0].runs, 8);
}

TEST_F(ResultReaderTest, UnknownRunOrSweepIsNotFoundNamingIt) {
  auto runs = reader_->Runs({.run = 4242});
  EXPECT_EQ(runs.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(runs.status().message(), "run 4242 does not exist");
  EXPECT_EQ(reader_->Curves({.run = 4242}).status().message(), "run 4242 does not exist");
  EXPECT_EQ(reader_->Evaluations({.sweep = 17}).status().message(), "sweep 17 does not exist");
  EXPECT_EQ(reader_->LatestCheckpoint(4242).status().code(), StatusCode::kNotFound);
}

TEST_F(ResultReaderTest, AggregatesRefuseSeedAndRunFilters) {
  EXPECT_EQ(reader_->Aggregates({.seed_index = 0}).status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(reader_->CurveAggregates({.run = 1}).status().code(), StatusCode::kInvalidArgument);
}

TEST_F(ResultReaderTest, SqlReturnsTypedCellsAndColumnNames) {
  auto t = reader_->Sql("SELECT 1 AS i, 2.5 AS r, 'x' AS s, NULL AS n, x'00ff' AS b");
  ASSERT_TRUE(t.ok()) << t.status();
  EXPECT_EQ(t->columns, (std::vector<std::string>{"i", "r", "s", "n", "b"}));
  ASSERT_EQ(t->rows.size(), 1u);
  EXPECT_EQ(std::get<int64_t>(t->rows[0][0]), 1);
  EXPECT_EQ(std::get<double>(t->rows[0][1]), 2.5);
  EXPECT_EQ(std::get<std::string>(t->rows[0][2]), "x");
  EXPECT_TRUE(std::holds_alternative<std::monostate>(t->rows[0][3]));
  EXPECT_EQ(std::get<BlobCell>(t->rows[0][4]).bytes, std::string("\0\xff", 2));
  auto count = reader_->Sql("SELECT count(*) FROM runs WHERE method = 'sac';  -- trailing comment");
  ASSERT_TRUE(count.ok()) << count.status();
  EXPECT_EQ(std::get<int64_t>(count->rows[0][0]), 4);
}

TEST_F(ResultReaderTest, SqlRefusesWritesSeveralStatementsAndAttachLeavingTheFileAlone) {
  store_.reset();  // no writer: the file must stay byte-identical
  const std::string before = ReadFileBytes(db_);
  for (const char* sql : {"DELETE FROM runs", "UPDATE runs SET status = 'failed'",
                          "INSERT INTO workers (name, host, pid) VALUES ('x', 'y', 1)",
                          "DROP TABLE episodes", "CREATE TABLE t (a)", "PRAGMA user_version = 9"}) {
    auto t = reader_->Sql(sql);
    EXPECT_EQ(t.status().code(), StatusCode::kInvalidArgument) << sql << ": " << t.status();
  }
  auto two = reader_->Sql("SELECT 1; DELETE FROM runs");
  EXPECT_EQ(two.status().message(), "one SQL statement at a time, please");
  EXPECT_FALSE(reader_->Sql("ATTACH DATABASE '" + dir_.File("x.db") + "' AS x").ok());
  auto typo = reader_->Sql("SELEC 1");
  EXPECT_EQ(typo.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(typo.status().message().find("syntax error"), std::string::npos) << typo.status();
  EXPECT_EQ(reader_->Sql("  -- nothing\n").status().code(), StatusCode::kInvalidArgument);
  reader_.reset();
  EXPECT_EQ(ReadFileBytes(db_), before);
  auto again = ResultReader::Open(db_);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(std::get<int64_t>((*again)->Sql("SELECT count(*) FROM runs")->rows[0][0]), 9);
}

TEST_F(ResultReaderTest, SeesCommitsOfTheOpenWriter) {
  auto run = store_->FindOrCreateRun({sweep_, "obstacle2d", "bt-sac-episode", 30, 3, 0, 0, "{}"});
  ASSERT_TRUE(run.ok());
  EXPECT_EQ(reader_->Runs({.method = "bt-sac-episode"})->size(), 1u);
  ASSERT_TRUE(store_->CommitCheckpoint(*run, FixtureCheckpoint(-1, 20, 0, 10, 32)).ok());
  EXPECT_EQ(reader_->Episodes({.run = *run})->size(), 20u);
}

}  // namespace
}  // namespace btrl::storage
