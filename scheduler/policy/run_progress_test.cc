#include "scheduler/policy/run_progress.h"

#include <gtest/gtest.h>


namespace btrl::scheduler {
namespace {

RunShape Shape() { return {.episodes = 4, .eval_every = 2, .num_training = 2, .num_validation = 3}; }

TrainResult Train(int64_t e) { return {.episode = e, .episode_return = 1.0 * e, .outcome = "timeout"}; }

TEST(RunProgressTest, HandsOutTheCurvePointBeforeTheFirstEpisodeAndTrainingInOrder) {
  RunProgress p(Shape(), 0, {});
  auto ready = p.Ready(10);
  ASSERT_EQ(ready.size(), 3u);  // curve point 0 on both training contexts, then episode 0
  EXPECT_EQ(ready[0], (WorkItem{WorkKind::kEvalCurve, 0, 0}));
  EXPECT_EQ(ready[1], (WorkItem{WorkKind::kEvalCurve, 0, 1}));
  EXPECT_EQ(ready[2], (WorkItem{WorkKind::kTrain, 0, 0}));
  p.Leased(ready[2]);
  EXPECT_EQ(p.Ready(10).size(), 2u) << "one training episode at a time";
  EXPECT_FALSE(p.CompleteTrain(Train(1))) << "out of order";
  EXPECT_TRUE(p.CompleteTrain(Train(0)));
  EXPECT_FALSE(p.CompleteTrain(Train(0))) << "a duplicate is refused";
  EXPECT_EQ(p.train_done(), 1);
}

TEST(RunProgressTest, CommitsACheckpointOnlyWithEveryResultItCovers) {
  RunProgress p(Shape(), 0, {});
  for (int e = 0; e < 2; ++e) {
    p.Leased({WorkKind::kTrain, e, 0});
    ASSERT_TRUE(p.CompleteTrain(Train(e)));
  }
  ASSERT_TRUE(p.OfferCheckpoint({.episodes_done = 2, .learner_state = "s2"}));
  EXPECT_FALSE(p.TakeCommit().has_value()) << "curve points 0 and 2 are missing";
  for (int64_t v : {0, 2}) {
    for (int c = 0; c < 2; ++c) {
      p.Leased({WorkKind::kEvalCurve, v, c});
      ASSERT_TRUE(p.CompleteEval({WorkKind::kEvalCurve, v, c}, {c, 10.0 + v + c, c == 0 ? "collision" : "success", 5}));
    }
  }
  auto c = p.TakeCommit();
  ASSERT_TRUE(c.has_value());
  EXPECT_EQ(c->checkpoint.learner_state, "s2");
  EXPECT_EQ(c->episodes.size(), 2u);
  ASSERT_EQ(c->curve.size(), 2u);
  EXPECT_DOUBLE_EQ(c->curve[1].mean_return, 12.5);
  EXPECT_EQ(c->curve[1].collisions, 1);
  EXPECT_EQ(c->curve[1].successes, 1);
  EXPECT_EQ(p.committed(), 2);
  EXPECT_FALSE(p.OfferCheckpoint({.episodes_done = 2})) << "not newer than the committed one";
}

TEST(RunProgressTest, ALostLeaseIsHandedOutAgainAndTheRunFinishesAfterValidation) {
  RunProgress p({.episodes = 1, .eval_every = 0, .num_training = 1, .num_validation = 2}, 0, {});
  auto r = p.Ready(10);
  ASSERT_EQ(r.size(), 1u);
  p.Leased(r[0]);
  p.Lost(r[0]);
  ASSERT_EQ(p.Ready(10).size(), 1u);
  p.Leased(r[0]);
  ASSERT_TRUE(p.CompleteTrain(Train(0)));
  ASSERT_TRUE(p.OfferCheckpoint({.episodes_done = 1}));
  ASSERT_TRUE(p.TakeCommit().has_value());
  EXPECT_FALSE(p.Finished());
  auto v = p.Ready(10);
  ASSERT_EQ(v.size(), 2u);
  for (const WorkItem& w : v) {
    p.Leased(w);
    ASSERT_TRUE(p.CompleteEval(w, {w.context_index, 1.0, "success", 3}));
  }
  EXPECT_TRUE(p.Finished());
}

TEST(RunProgressTest, AWindowOfTwoLeasesTheNextEpisodeEarlyAndKeepsResultsInOrder) {
  RunShape shape{.episodes = 3, .eval_every = 0, .num_training = 1, .num_validation = 1, .train_window = 2};
  RunProgress p(shape, 0, {});
  auto ready = p.Ready(10);
  ASSERT_EQ(ready.size(), 2u);
  EXPECT_EQ(ready[0], (WorkItem{WorkKind::kTrain, 0, 0}));
  EXPECT_EQ(ready[1], (WorkItem{WorkKind::kTrain, 1, 0}));
  p.Leased(ready[0]);
  ASSERT_TRUE(p.NextTrain().has_value());
  EXPECT_EQ(p.NextTrain()->episode, 1);
  p.Leased(ready[1]);
  EXPECT_FALSE(p.NextTrain().has_value()) << "episode 2 waits until episode 0 is back";
  EXPECT_TRUE(p.Ready(10).empty());
  // Episode 1's summary overtakes episode 0's: it is held, not counted.
  EXPECT_TRUE(p.CompleteTrain(Train(1)));
  EXPECT_FALSE(p.CompleteTrain(Train(1))) << "a duplicate is refused";
  EXPECT_EQ(p.train_done(), 0);
  EXPECT_FALSE(p.NextTrain().has_value()) << "episode 1 is back, episode 2 is outside the window";
  // Episode 0 is lost and handed out again; episode 1 stays back.
  p.Lost({WorkKind::kTrain, 0, 0});
  ASSERT_EQ(p.Ready(10).size(), 1u);
  EXPECT_EQ(p.Ready(10)[0].episode, 0);
  p.Leased({WorkKind::kTrain, 0, 0});
  EXPECT_TRUE(p.CompleteTrain(Train(0)));
  EXPECT_EQ(p.train_done(), 2) << "0 and the held 1 count together";
  EXPECT_EQ(p.NextTrain()->episode, 2);
  ASSERT_TRUE(p.OfferCheckpoint({.episodes_done = 2}));
  auto c = p.TakeCommit();
  ASSERT_TRUE(c.has_value());
  ASSERT_EQ(c->episodes.size(), 2u);
  EXPECT_EQ(c->episodes[0].episode, 0);
  EXPECT_EQ(c->episodes[1].episode, 1);
}

TEST(RunProgressTest, RewindingForgetsResultsHeldAheadOfTheWindow) {
  RunShape shape{.episodes = 4, .eval_every = 0, .num_training = 1, .num_validation = 1, .train_window = 2};
  RunProgress p(shape, 0, {});
  p.Leased({WorkKind::kTrain, 0, 0});
  p.Leased({WorkKind::kTrain, 1, 0});
  ASSERT_TRUE(p.CompleteTrain(Train(1)));
  p.RewindToCommitted();
  EXPECT_EQ(p.train_done(), 0);
  ASSERT_EQ(p.Ready(10).size(), 2u) << "both episodes are handed out again";
  p.Leased({WorkKind::kTrain, 0, 0});
  p.Leased({WorkKind::kTrain, 1, 0});
  ASSERT_TRUE(p.CompleteTrain(Train(0)));
  EXPECT_EQ(p.train_done(), 1) << "the result held before the rewind is gone";
}

}  // namespace
}  // namespace btrl::scheduler
