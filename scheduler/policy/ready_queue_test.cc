#include "scheduler/policy/ready_queue.h"

#include <gtest/gtest.h>

namespace btrl::scheduler {
namespace {

TEST(ReadyQueueTest, ServesEvaluationWorkFirstThenTrainingEachInArrivalOrder) {
  ReadyQueue q;
  q.Set(1, Readiness::kTrain);
  q.Set(2, Readiness::kEval);
  q.Set(3, Readiness::kTrain);
  q.Set(4, Readiness::kEval);
  EXPECT_EQ(q.Pop(), 2);
  EXPECT_EQ(q.Pop(), 4);
  EXPECT_EQ(q.Pop(), 1);
  EXPECT_EQ(q.Pop(), 3);
  EXPECT_FALSE(q.Pop().has_value());
}

TEST(ReadyQueueTest, ARunServedGoesToTheBackAndAnUnchangedSetKeepsItsPlace) {
  ReadyQueue q;
  q.Set(1, Readiness::kTrain);
  q.Set(2, Readiness::kTrain);
  q.Set(1, Readiness::kTrain);  // no change: 1 stays first
  EXPECT_EQ(q.Pop(), 1);
  q.Set(1, Readiness::kTrain);  // still has work after its lease: behind 2
  EXPECT_EQ(q.Pop(), 2);
  EXPECT_EQ(q.Pop(), 1);
}

TEST(ReadyQueueTest, ARemovedOrChangedRunIsNotServedFromItsOldPlace) {
  ReadyQueue q;
  q.Set(1, Readiness::kEval);
  q.Set(2, Readiness::kEval);
  q.Set(1, Readiness::kTrain);
  q.Remove(2);
  EXPECT_EQ(q.size(), 1u);
  EXPECT_EQ(q.Of(1), Readiness::kTrain);
  EXPECT_EQ(q.Pop(), 1);
  EXPECT_FALSE(q.Pop().has_value());
  EXPECT_EQ(q.size(), 0u);
}

TEST(ReadyQueueTest, TrainingAheadOfAnEpisodeStillOutComesAfterEveryNextTrainingEpisode) {
  ReadyQueue q;
  q.Set(1, Readiness::kTrainAhead);
  q.Set(2, Readiness::kTrain);
  q.Set(3, Readiness::kEval);
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.Pop(), 3);
  EXPECT_EQ(q.Pop(), 2);
  EXPECT_EQ(q.Pop(), 1);
  EXPECT_FALSE(q.Pop().has_value());
}

}  // namespace
}  // namespace btrl::scheduler
