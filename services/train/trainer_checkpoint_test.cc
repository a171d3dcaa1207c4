#include "services/train/trainer_checkpoint.h"

#include <gtest/gtest.h>

#include "core/rl/replay_buffer.h"
#include "services/train/testing/tiny_options.h"

namespace btrl::train {
namespace {

TrainOptions Small(const std::string& m) { return testing::TinyOptions(m, /*episodes=*/60, /*eval_every=*/10); }

// Trains to `stop`, checkpoints, restores into a fresh trainer and finishes there; the curve and
// the validation evaluation must equal an uninterrupted run's exactly.
void ExpectExactResume(const TrainOptions& o, int stop) {
  auto straight = Trainer::Create(o);
  ASSERT_TRUE(straight.ok());
  ASSERT_TRUE((*straight)->TrainAll(nullptr).ok());
  auto straight_eval = (*straight)->Evaluate((*straight)->validation_contexts());
  ASSERT_TRUE(straight_eval.ok());

  auto first = Trainer::Create(o);
  ASSERT_TRUE(first.ok());
  while ((*first)->episodes_done() < stop) ASSERT_TRUE((*first)->TrainEpisode(nullptr).ok());
  const checkpoint::TrainerCheckpoint c = CaptureCheckpoint(**first);
  const int64_t total = (*first)->learner().table().buffer().total_added();
  const int64_t from = std::max<int64_t>(0, total - (*first)->learner().table().buffer().capacity());
  const std::string rows = ReplayRowBytes(**first, from, total);
  // Through the wire format, as storage would hold it.
  checkpoint::TrainerCheckpoint parsed;
  ASSERT_TRUE(parsed.ParseFromString(c.SerializeAsString()));
  first->reset();

  auto resumed = Trainer::Create(o);
  ASSERT_TRUE(resumed.ok());
  ASSERT_TRUE(RestoreCheckpoint(parsed, rows, resumed->get()).ok());
  ASSERT_TRUE((*resumed)->TrainAll(nullptr).ok());
  auto resumed_eval = (*resumed)->Evaluate((*resumed)->validation_contexts());
  ASSERT_TRUE(resumed_eval.ok());

  ASSERT_EQ((*resumed)->curve().size(), (*straight)->curve().size());
  for (size_t i = 0; i < (*straight)->curve().size(); ++i) {
    EXPECT_EQ((*resumed)->curve()[i].mean_return, (*straight)->curve()[i].mean_return) << i;
  }
  for (size_t i = 0; i < straight_eval->contexts.size(); ++i) {
    EXPECT_EQ(resumed_eval->contexts[i].episode_return, straight_eval->contexts[i].episode_return);
  }
  EXPECT_EQ((*resumed)->env_steps(), (*straight)->env_steps());
}

TEST(TrainerCheckpointTest, ResumedBtSacRunIsIdenticalToAnUninterruptedOne) {
  ExpectExactResume(Small("bt-sac"), 27);
}

TEST(TrainerCheckpointTest, ResumedFlatSacRunIsIdenticalToAnUninterruptedOne) {
  TrainOptions o = Small("sac");
  o.episodes = 12;
  ExpectExactResume(o, 5);
}

TEST(TrainerCheckpointTest, ResumeAfterTheReplayRingWrappedIsExact) {
  TrainOptions o = Small("bt-sac");
  o.buffer_size = 50;  // wraps after ~17 episodes
  ExpectExactResume(o, 33);
}

TEST(TrainerCheckpointTest, ACheckpointOfOtherOptionsIsRefused) {
  auto a = Trainer::Create(Small("bt-sac"));
  ASSERT_TRUE(a.ok());
  const auto c = CaptureCheckpoint(**a);
  TrainOptions other = Small("bt-sac");
  other.seed = 7;
  auto b = Trainer::Create(other);
  ASSERT_TRUE(b.ok());
  Status s = RestoreCheckpoint(c, "", b->get());
  EXPECT_EQ(s.code(), StatusCode::kFailedPrecondition);
  EXPECT_NE(s.message().find("other options"), std::string::npos);
}

TEST(TrainerCheckpointTest, ATruncatedReplayLogIsDataLoss) {
  auto a = Trainer::Create(Small("bt-sac"));
  ASSERT_TRUE(a.ok());
  for (int i = 0; i < 5; ++i) ASSERT_TRUE((*a)->TrainEpisode(nullptr).ok());
  const auto c = CaptureCheckpoint(**a);
  std::string rows = ReplayRowBytes(**a, 0, (*a)->learner().table().buffer().total_added());
  rows.resize(rows.size() - 61);
  auto b = Trainer::Create(Small("bt-sac"));
  ASSERT_TRUE(b.ok());
  EXPECT_EQ(RestoreCheckpoint(c, rows, b->get()).code(), StatusCode::kDataLoss);
}

}  // namespace
}  // namespace btrl::train
