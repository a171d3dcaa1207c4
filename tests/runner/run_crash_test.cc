// A real training run whose writer dies in the middle of a checkpoint write: the crash VFS kills
// the process after part of the checkpoint's WAL frames are written. The database then opens,
// passes `btrl db check`, the run resumes from the previous checkpoint, and its rows equal an
// uninterrupted run's.
#include <gtest/gtest.h>

#include <sstream>

#include "services/cli/commands.h"
#include "services/config/sweep_config.h"
#include "services/runner/recorded_run.h"
#include "services/train/run_options.h"
#include "services/train/testing/tiny_options.h"
#include "storage/result_reader.h"
#include "storage/testing/capture.h"
#include "storage/testing/temp_dir.h"
#include "tests/storage/crash_helpers.h"
#include "tests/storage/crash_vfs.h"

namespace btrl::runner {
namespace {

namespace st = storage::testing;

train::TrainOptions Tiny() {
  train::TrainOptions o = train::testing::TinyOptions("bt-sac", /*episodes=*/60, /*eval_every=*/10);
  o.hidden = {64, 64};  // a state large enough that the crash lands inside its WAL frames
  return o;
}

RecordedRunOptions Every10() {
  RecordedRunOptions r;
  r.checkpoint_every = 10;
  r.worker = "test";
  return r;
}

// Creates the sweep and run 1 in `db` with the given VFS.
std::unique_ptr<storage::ResultStore> OpenWithRun(const std::string& db, const std::string& vfs) {
  auto store = storage::ResultStore::Open(db, {.vfs = vfs});
  EXPECT_TRUE(store.ok()) << store.status();
  auto sweep = (*store)->CreateSweep("crash", config::ToText(SweepConfigFor(Tiny(), 10)));
  EXPECT_TRUE(sweep.ok());
  const train::TrainOptions o = Tiny();
  auto run = (*store)->FindOrCreateRun({*sweep, o.task.name, "bt-sac", o.num_contexts,
                                        o.task.num_actions, 0, o.seed, "{}"});
  EXPECT_TRUE(run.ok() && *run == 1);
  return std::move(*store);
}

std::string Rows(const std::string& db) {
  auto reader = storage::ResultReader::Open(db);
  EXPECT_TRUE(reader.ok()) << reader.status();
  const auto episodes = (*reader)->Episodes();
  const auto curves = (*reader)->Curves();
  const auto evals = (*reader)->Evaluations();
  EXPECT_TRUE(episodes.ok() && curves.ok() && evals.ok());
  std::ostringstream os;
  os.precision(17);
  for (const auto& e : *episodes) os << "e " << e.row.episode << " " << e.row.episode_return << " " << e.row.outcome << "\n";
  for (const auto& c : *curves) os << "c " << c.point.episode << " " << c.point.mean_return << "\n";
  for (const auto& v : *evals) os << "v " << v.row.context_idx << " " << v.row.episode_return << "\n";
  return os.str();
}

TEST(RunCrashTest, KilledInsideACheckpointWriteResumesFromThePreviousOneExactly) {
  st::TempDir dir;
  const std::string straight = dir.File("straight.db"), crashed = dir.File("crashed.db");
  {
    auto store = OpenWithRun(straight, "");
    auto rr = RecordedRun::Open(store.get(), 1, Tiny(), Every10());
    ASSERT_TRUE(rr.ok());
    ASSERT_TRUE((*rr)->Run(nullptr).ok());
  }
  // The child trains to the checkpoint at 30, then arms the crash VFS: the next checkpoint (40)
  // dies after 6000 bytes of its WAL frames, mid-transaction.
  const int pid = st::ForkChild([&] {
    st::RegisterCrashVfs();
    auto store = OpenWithRun(crashed, st::kCrashVfsName);
    auto rr = RecordedRun::Open(store.get(), 1, Tiny(), Every10());
    if (!rr.ok() || !(*rr)->TrainUntil(30, nullptr).ok()) return 3;
    st::ArmCrash(st::CrashTarget::kWal, 6000);
    (void)(*rr)->TrainUntil(40, nullptr);
    return 4;  // not reached: the VFS exits inside the commit
  });
  ASSERT_EQ(st::WaitChild(pid), st::kCrashExitCode) << "the writer did not die inside the commit";

  const st::CapturedRun check = st::RunCapturing([&] { return cli::DbCommand({"check", "--db", crashed}); });
  EXPECT_EQ(check.code, 0) << check.out << check.err;
  {
    auto store = storage::ResultStore::Open(crashed);
    ASSERT_TRUE(store.ok()) << store.status();
    auto rr = RecordedRun::Open(store->get(), 1, Tiny(), Every10());
    ASSERT_TRUE(rr.ok()) << rr.status();
    EXPECT_EQ((*rr)->resumed_from(), 30);
    ASSERT_TRUE((*rr)->Run(nullptr).ok());
  }
  const std::string a = Rows(straight), b = Rows(crashed);
  EXPECT_NE(a.find("e 59 "), std::string::npos);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace btrl::runner
