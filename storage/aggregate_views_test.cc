// The aggregate views against numbers computed by hand (sample std, n - 1 denominator).
#include <gtest/gtest.h>

#include <cmath>

#include "storage/result_reader.h"
#include "storage/result_store.h"
#include "storage/testing/temp_dir.h"

namespace btrl::storage {
namespace {

using testing::TempDir;

std::vector<EvaluationRow> Eval(const std::vector<double>& returns, const std::vector<std::string>& outcomes) {
  std::vector<EvaluationRow> out;
  for (size_t i = 0; i < returns.size(); ++i) {
    out.push_back({static_cast<int>(i), {0.1 * static_cast<double>(i), 0.1, 0.3}, returns[i], outcomes[i], 50});
  }
  return out;
}

CheckpointWrite Curve(int episode, std::vector<CurveRow> points) {
  CheckpointWrite w;
  w.episode = episode;
  w.state.assign(1, 's');  // (not = "s": GCC 12 warns falsely, -Wrestrict)
  w.curve = std::move(points);
  w.replay_capacity = 100;
  return w;
}

class AggregateViewsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    db_ = dir_.File("agg.db");
    auto s = ResultStore::Open(db_);
    ASSERT_TRUE(s.ok()) << s.status();
    store_ = std::move(*s);
    sweep_ = *store_->CreateSweep("table1", "");
  }
  int64_t Run(const std::string& method, int n, int seed) {
    auto r = store_->FindOrCreateRun({sweep_, "obstacle2d", method, n, 3, seed, seed, "{}"});
    BTRL_CHECK(r.ok()) << r.status();
    return *r;
  }

  TempDir dir_;
  std::string db_;
  std::unique_ptr<ResultStore> store_;
  int64_t sweep_ = 0;
};

TEST_F(AggregateViewsTest, ValidationAggregatesGiveMeanAndSampleStdOverSeeds) {
  // bt-sac, 5 contexts: validation means 25, 30, 65 and collision counts 2, 0, 1.
  ASSERT_TRUE(store_->FinishRun(Run("bt-sac", 5, 0), Eval({10, 20, 30, 40}, {"collision", "success", "success", "collision"})).ok());
  ASSERT_TRUE(store_->FinishRun(Run("bt-sac", 5, 1), Eval({30, 30, 30, 30}, {"success", "success", "success", "success"})).ok());
  ASSERT_TRUE(store_->FinishRun(Run("bt-sac", 5, 2), Eval({50, 60, 70, 80}, {"collision", "timeout", "success", "success"})).ok());
  // A fourth seed still running has no evaluation and does not count.
  ASSERT_TRUE(store_->MarkRunStarted(Run("bt-sac", 5, 3)).ok());
  // sac, 1 context: a single seed has no std.
  ASSERT_TRUE(store_->FinishRun(Run("sac", 1, 0), Eval({-5, 5}, {"collision", "collision"})).ok());

  auto reader = ResultReader::Open(db_);
  ASSERT_TRUE(reader.ok());
  auto agg = (*reader)->Aggregates({.sweep = sweep_});
  ASSERT_TRUE(agg.ok()) << agg.status();
  ASSERT_EQ(agg->size(), 2u);
  const ValidationAggregate& bt = (*agg)[0];
  EXPECT_EQ(bt.method, "bt-sac");
  EXPECT_EQ(bt.num_contexts, 5);
  EXPECT_EQ(bt.n_seeds, 3);
  EXPECT_DOUBLE_EQ(bt.mean_return, 40.0);  // (25 + 30 + 65) / 3
  ASSERT_TRUE(bt.std_return.has_value());
  EXPECT_NEAR(*bt.std_return, std::sqrt((225.0 + 100.0 + 625.0) / 2.0), 1e-12);  // 21.7945
  EXPECT_DOUBLE_EQ(bt.mean_collisions, 1.0);
  ASSERT_TRUE(bt.std_collisions.has_value());
  EXPECT_NEAR(*bt.std_collisions, 1.0, 1e-12);

  const ValidationAggregate& sac = (*agg)[1];
  EXPECT_EQ(sac.method, "sac");
  EXPECT_EQ(sac.n_seeds, 1);
  EXPECT_DOUBLE_EQ(sac.mean_return, 0.0);
  EXPECT_DOUBLE_EQ(sac.mean_collisions, 2.0);
  EXPECT_FALSE(sac.std_return.has_value());
  EXPECT_FALSE(sac.std_collisions.has_value());

  auto only_sac = (*reader)->Aggregates({.method = "sac"});
  ASSERT_TRUE(only_sac.ok());
  EXPECT_EQ(only_sac->size(), 1u);
}

TEST_F(AggregateViewsTest, CurveAggregatesCountTheSeedsThatHaveEachPoint) {
  const int64_t a = Run("bt-sac", 10, 0), b = Run("bt-sac", 10, 1), c = Run("bt-sac", 10, 2);
  ASSERT_TRUE(store_->CommitCheckpoint(a, Curve(20, {{0, 1, 1, 0}, {20, 10, 0, 4}})).ok());
  ASSERT_TRUE(store_->CommitCheckpoint(b, Curve(20, {{0, 2, 3, 0}, {20, 20, 0, 5}})).ok());
  ASSERT_TRUE(store_->CommitCheckpoint(c, Curve(0, {{0, 3, 2, 1}})).ok());  // still at episode 0

  auto reader = ResultReader::Open(db_);
  ASSERT_TRUE(reader.ok());
  auto curve = (*reader)->CurveAggregates({.num_contexts = 10});
  ASSERT_TRUE(curve.ok()) << curve.status();
  ASSERT_EQ(curve->size(), 2u);
  EXPECT_EQ((*curve)[0].episode, 0);
  EXPECT_EQ((*curve)[0].n_seeds, 3);
  EXPECT_DOUBLE_EQ((*curve)[0].mean_return, 2.0);
  EXPECT_NEAR(*(*curve)[0].std_return, 1.0, 1e-12);
  EXPECT_DOUBLE_EQ((*curve)[0].mean_collisions, 2.0);
  EXPECT_NEAR((*curve)[0].mean_successes, 1.0 / 3.0, 1e-12);
  EXPECT_EQ((*curve)[1].episode, 20);
  EXPECT_EQ((*curve)[1].n_seeds, 2);
  EXPECT_DOUBLE_EQ((*curve)[1].mean_return, 15.0);
  EXPECT_NEAR(*(*curve)[1].std_return, std::sqrt(50.0), 1e-12);
}

}  // namespace
}  // namespace btrl::storage
