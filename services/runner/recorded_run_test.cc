#include "services/runner/recorded_run.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "services/config/sweep_config.h"
#include "services/train/run_options.h"
#include "services/train/testing/tiny_options.h"
#include "services/train/trainer_checkpoint.h"
#include "storage/result_reader.h"

namespace btrl::runner {
namespace {

train::TrainOptions Tiny() {
  return train::testing::TinyOptions("bt-sac", /*episodes=*/50, /*eval_every=*/10);
}

class RecordedRunTest : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("btrl_runner_" + std::to_string(getpid()) + "_" +
            testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // A one-run sweep for o in a fresh database; returns the store and the run id.
  std::pair<std::unique_ptr<storage::ResultStore>, int64_t> NewRun(const std::string& name,
                                                                   const train::TrainOptions& o) {
    auto store = storage::ResultStore::Open((dir_ / name).string());
    EXPECT_TRUE(store.ok()) << store.status();
    auto sweep = (*store)->CreateSweep("test", config::ToText(SweepConfigFor(o, 10)));
    EXPECT_TRUE(sweep.ok());
    storage::RunRecord r{*sweep, o.task.name, o.method,
                         o.num_contexts, o.task.num_actions, 0, o.seed, "{}"};
    auto run = (*store)->FindOrCreateRun(r);
    EXPECT_TRUE(run.ok()) << run.status();
    return {std::move(*store), *run};
  }

  std::string Path(const std::string& name) const { return (dir_ / name).string(); }

  std::filesystem::path dir_;
};

RecordedRunOptions Every(int n) {
  RecordedRunOptions o;
  o.checkpoint_every = n;
  o.worker = "test";
  return o;
}

TEST_F(RecordedRunTest, ARunLandsInTheDatabaseWithEveryRowKind) {
  auto [store, run] = NewRun("a.db", Tiny());
  auto rr = RecordedRun::Open(store.get(), run, Tiny(), Every(10));
  ASSERT_TRUE(rr.ok()) << rr.status();
  auto eval = (*rr)->Run(nullptr);
  ASSERT_TRUE(eval.ok()) << eval.status();
  auto reader = storage::ResultReader::Open(Path("a.db"));
  ASSERT_TRUE(reader.ok());
  storage::RunFilter f;
  f.run = run;
  EXPECT_EQ((*reader)->Episodes(f)->size(), 50u);
  EXPECT_EQ((*reader)->Curves(f)->size(), 6u);  // episodes 0, 10, ..., 50
  EXPECT_EQ((*reader)->Evaluations(f)->size(), 4u);
  auto runs = (*reader)->Runs(f);
  ASSERT_EQ(runs->size(), 1u);
  EXPECT_EQ((*runs)[0].status, "finished");
  EXPECT_EQ((*reader)->Contexts(run, storage::ContextSetKind::kTraining)->size(), 3u);
  // A finished run cannot be resumed.
  auto again = RecordedRun::Open(store.get(), run, Tiny(), Every(10));
  EXPECT_EQ(again.status().code(), StatusCode::kFailedPrecondition);
}

// The rows of run `run` in `path`, without wall times and worker names.
std::string Rows(const std::string& path, int64_t run) {
  auto reader = storage::ResultReader::Open(path);
  EXPECT_TRUE(reader.ok());
  storage::RunFilter f;
  f.run = run;
  std::ostringstream os;
  os.precision(17);
  const auto episodes = (*reader)->Episodes(f);
  const auto curves = (*reader)->Curves(f);
  const auto evals = (*reader)->Evaluations(f);
  EXPECT_TRUE(episodes.ok() && curves.ok() && evals.ok());
  for (const auto& e : *episodes) {
    os << "e " << e.row.episode << " " << e.row.context_idx << " " << e.row.episode_return << " "
       << e.row.outcome << " " << e.row.steps << " " << e.row.transitions << "\n";
  }
  for (const auto& c : *curves) os << "c " << c.point.episode << " " << c.point.mean_return << "\n";
  for (const auto& v : *evals) os << "v " << v.row.context_idx << " " << v.row.episode_return << "\n";
  return os.str();
}

TEST_F(RecordedRunTest, AResumedRunWritesTheSameRowsAsAnUninterruptedOne) {
  {
    auto [store, run] = NewRun("straight.db", Tiny());
    auto rr = RecordedRun::Open(store.get(), run, Tiny(), Every(10));
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->Run(nullptr).ok());
  }
  int64_t run_id = 0;
  {
    auto [store, run] = NewRun("resumed.db", Tiny());
    run_id = run;
    auto rr = RecordedRun::Open(store.get(), run, Tiny(), Every(10));
    ASSERT_TRUE(rr.ok());
    // The process "stops" after 27 episodes: the last checkpoint is at 20, episodes 20..26 and the
    // curve point at 30 are lost.
    ASSERT_TRUE((*rr)->TrainUntil(27, nullptr).ok());
  }
  {
    auto store = storage::ResultStore::Open(Path("resumed.db"));
    ASSERT_TRUE(store.ok());
    auto rr = RecordedRun::Open(store->get(), run_id, Tiny(), Every(10));
    ASSERT_TRUE(rr.ok()) << rr.status();
    EXPECT_EQ((*rr)->resumed_from(), 20);
    ASSERT_TRUE((*rr)->Run(nullptr).ok());
  }
  const std::string a = Rows(Path("straight.db"), 1), b = Rows(Path("resumed.db"), run_id);
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, b);
}

TEST_F(RecordedRunTest, ResumingWithOtherOptionsIsRefused) {
  auto [store, run] = NewRun("a.db", Tiny());
  {
    auto rr = RecordedRun::Open(store.get(), run, Tiny(), Every(10));
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->TrainUntil(10, nullptr).ok());
  }
  train::TrainOptions other = Tiny();
  other.learning_rate = 1e-3;
  auto rr = RecordedRun::Open(store.get(), run, other, Every(10));
  ASSERT_FALSE(rr.ok());
  EXPECT_NE(rr.status().message().find("other options"), std::string::npos) << rr.status();
}

TEST(RunOptionsTest, FlagsRoundTripThroughTheOneCellSweep) {
  train::TrainOptions o = Tiny();
  o.seed = 7;
  o.reward_scale = 0.02;
  o.one_hot_index = true;
  o.context_order = rollout::ContextOrder::kCycle;
  auto loaded = config::SweepConfigFromText(config::ToText(train::SweepConfigFor(o, 25)), "flags");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  auto back = train::TrainOptionsFor(loaded->config, train::RunSpecFor(o));
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(train::OptionsFingerprint(*back), train::OptionsFingerprint(o));
  EXPECT_EQ(loaded->config.checkpoint_every(), 25);
}

}  // namespace
}  // namespace btrl::runner
