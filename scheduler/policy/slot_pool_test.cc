#include "scheduler/policy/slot_pool.h"

#include <gtest/gtest.h>


namespace btrl::scheduler {
namespace {

TEST(SlotPoolTest, FillsTheLearnerWithMostFreeSlotsFirstTiesById) {
  SlotPool pool;
  ASSERT_TRUE(pool.AddLearner("b", "host-b", 2).ok());
  ASSERT_TRUE(pool.AddLearner("a", "host-a", 2).ok());
  ASSERT_TRUE(pool.AddLearner("c", "host-c", 3).ok());
  std::vector<std::string> got;
  for (int64_t run = 1; run <= 7; ++run) got.push_back(pool.Acquire(run).value());
  EXPECT_EQ(got, (std::vector<std::string>{"c", "a", "b", "c", "a", "b", "c"}));
  EXPECT_FALSE(pool.Acquire(8).has_value()) << "every slot is taken";
  EXPECT_EQ(pool.free_slots(), 0);
}

TEST(SlotPoolTest, ALostHostGivesBackItsRunsAndTakesItsSlotsAway) {
  SlotPool pool;
  ASSERT_TRUE(pool.AddLearner("l1", "h1", 2).ok());
  ASSERT_TRUE(pool.AddLearner("l2", "h2", 2).ok());
  for (int64_t run : {10, 11, 12, 13}) ASSERT_TRUE(pool.Acquire(run).has_value());
  EXPECT_EQ(pool.RemoveHost("h1"), (std::vector<int64_t>{10, 12}));
  EXPECT_EQ(pool.total_slots(), 2);
  EXPECT_EQ(pool.LearnerOf(10), nullptr);
  ASSERT_NE(pool.LearnerOf(11), nullptr);
  EXPECT_EQ(*pool.LearnerOf(11), "l2");
  EXPECT_TRUE(pool.RemoveHost("h1").empty()) << "a host removed twice has nothing left";
}

TEST(SlotPoolTest, AHostThatComesBackGetsTheNextRuns) {
  SlotPool pool;
  ASSERT_TRUE(pool.AddLearner("l1", "h1", 4).ok());
  ASSERT_TRUE(pool.AddLearner("l2", "h2", 4).ok());
  for (int64_t run = 0; run < 6; ++run) ASSERT_TRUE(pool.Acquire(run).has_value());
  pool.RemoveLearner("l1");
  ASSERT_TRUE(pool.AddLearner("l1", "h1", 4).ok()) << "a returning learner registers again";
  EXPECT_EQ(pool.Acquire(100).value(), "l1");
  EXPECT_EQ(pool.Acquire(101).value(), "l1");
}

TEST(SlotPoolTest, AReleasedSlotIsReusedAndBadLearnersAreRefusedWithTheirName) {
  SlotPool pool;
  ASSERT_TRUE(pool.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(pool.Acquire(1).has_value());
  EXPECT_FALSE(pool.Acquire(2).has_value());
  EXPECT_TRUE(pool.Release(1));
  EXPECT_FALSE(pool.Release(1)) << "nothing to release twice";
  EXPECT_EQ(pool.Acquire(2).value(), "l1");
  Status dup = pool.AddLearner("l1", "h9", 2);
  EXPECT_EQ(dup.code(), StatusCode::kAlreadyExists);
  EXPECT_NE(dup.message().find("l1"), std::string::npos);
  Status zero = pool.AddLearner("l2", "h2", 0);
  EXPECT_EQ(zero.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(zero.message().find("l2"), std::string::npos);
  EXPECT_FALSE(pool.AddLearner("l3", "", 1).ok());
}

TEST(SlotPoolTest, ARelievedRunStaysOnItsLearnerAndItsSlotTakesTheNextRun) {
  SlotPool pool;
  ASSERT_TRUE(pool.AddLearner("l1", "h1", 1).ok());
  ASSERT_EQ(pool.Acquire(1).value(), "l1");
  EXPECT_FALSE(pool.Acquire(2).has_value());
  EXPECT_TRUE(pool.Relieve(1));
  EXPECT_FALSE(pool.Relieve(1)) << "it holds no slot any more";
  EXPECT_EQ(*pool.LearnerOf(1), "l1");
  EXPECT_EQ(pool.free_slots(), 1);
  ASSERT_EQ(pool.Acquire(2).value(), "l1");
  EXPECT_EQ(pool.hosted(), 2u);
  EXPECT_EQ(pool.holding(), 1);
  EXPECT_TRUE(pool.Release(1));
  EXPECT_EQ(pool.free_slots(), 0) << "releasing a relieved run frees nothing";
  ASSERT_TRUE(pool.Relieve(2));
  ASSERT_TRUE(pool.Acquire(3).has_value());
  EXPECT_EQ(pool.RemoveLearner("l1"), (std::vector<int64_t>{2, 3})) << "relieved runs go with their learner";
  EXPECT_EQ(pool.holding(), 0);
  EXPECT_EQ(pool.free_slots(), 0);
}

}  // namespace
}  // namespace btrl::scheduler
