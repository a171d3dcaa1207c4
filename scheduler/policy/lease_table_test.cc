#include "scheduler/policy/lease_table.h"

#include <gtest/gtest.h>

namespace btrl::scheduler {
namespace {

const WorkItem kTrain0{WorkKind::kTrain, 0, 0};
WorkItem Eval(int c) { return {WorkKind::kEvalCurve, 0, c}; }

TEST(LeaseTableTest, GrantsToTheWorkerIdleLongestAndOneLeasePerWorker) {
  LeaseTable t;
  ASSERT_TRUE(t.AddWorker("w1", "h1").ok());
  ASSERT_TRUE(t.AddWorker("w2", "h2").ok());
  const Lease a = t.Grant(1, 1, kTrain0);
  const Lease b = t.Grant(2, 1, Eval(0));
  EXPECT_EQ(a.worker, "w1");
  EXPECT_EQ(b.worker, "w2");
  EXPECT_NE(a.id, b.id);
  EXPECT_FALSE(t.HasIdle());
  ASSERT_TRUE(t.End(a.id).has_value());
  EXPECT_FALSE(t.End(a.id).has_value()) << "a duplicate result finds no lease";
  EXPECT_EQ(t.Grant(3, 1, Eval(1)).worker, "w1");
}

TEST(LeaseTableTest, ALostHostReturnsTheLeasesOfItsWorkersOnly) {
  LeaseTable t;
  ASSERT_TRUE(t.AddWorker("a1", "A").ok());
  ASSERT_TRUE(t.AddWorker("b1", "B").ok());
  ASSERT_TRUE(t.AddWorker("a2", "A").ok());
  ASSERT_TRUE(t.AddWorker("a3", "A").ok());  // stays idle
  const Lease l1 = t.Grant(1, 1, kTrain0);    // a1
  const Lease l2 = t.Grant(2, 1, kTrain0);    // b1
  const Lease l3 = t.Grant(3, 1, Eval(0));    // a2
  const std::vector<Lease> lost = t.RemoveHost("A");
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[0].id, l1.id);
  EXPECT_EQ(lost[1].id, l3.id);
  EXPECT_EQ(t.workers(), 1u);
  EXPECT_EQ(t.idle(), 0u) << "the idle worker on A went with it";
  EXPECT_NE(t.Find(l2.id), nullptr);
  EXPECT_FALSE(t.End(l1.id).has_value()) << "a late result from a lost worker is refused";
}

TEST(LeaseTableTest, AWorkerThatComesBackIsIdleAgainAndEndingARunFreesItsWorkers) {
  LeaseTable t;
  ASSERT_TRUE(t.AddWorker("w1", "h1").ok());
  ASSERT_TRUE(t.AddWorker("w2", "h1").ok());
  t.Grant(7, 3, kTrain0);
  t.Grant(7, 3, Eval(2));
  EXPECT_EQ(t.LeasesOf(7), 2u);
  const std::vector<Lease> ended = t.EndRun(7);
  EXPECT_EQ(ended.size(), 2u);
  EXPECT_EQ(t.idle(), 2u);
  EXPECT_EQ(t.leases(), 0u);
  t.RemoveHost("h1");
  EXPECT_EQ(t.AddWorker("w1", "h1").code(), StatusCode::kOk);
  EXPECT_EQ(t.AddWorker("w1", "h1").code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(t.idle(), 1u);
  EXPECT_EQ(t.Grant(8, 1, kTrain0).worker, "w1");
  EXPECT_EQ(t.AddWorker("", "h1").code(), StatusCode::kInvalidArgument);
}

TEST(LeaseTableTest, AGrantInAPoolGoesToAWorkerServingItAndTakesItOutOfEveryPool) {
  LeaseTable t(uint64_t{3} << 32);
  const uint32_t a = t.PoolId("a"), b = t.PoolId("b");
  ASSERT_TRUE(t.AddWorker("ab", "h1", {"a", "b"}).ok());
  ASSERT_TRUE(t.AddWorker("b", "h2", {"b"}).ok());
  EXPECT_EQ(t.idle(a), 1u);
  EXPECT_EQ(t.idle(b), 2u);
  EXPECT_EQ(t.idle(), 2u);
  const Lease first = t.Grant(b, 1, 1, kTrain0, 5.0);
  EXPECT_EQ(first.worker, "ab") << "idle longest in pool b";
  EXPECT_EQ(first.granted_at, 5.0);
  EXPECT_EQ(first.id, (uint64_t{3} << 32) ^ 1) << "salted id";
  EXPECT_FALSE(t.HasIdle(a)) << "the worker of pool a is busy in pool b";
  EXPECT_EQ(t.LeaseOf("ab")->id, first.id);
  EXPECT_EQ(t.LeaseOf("b"), nullptr);
  EXPECT_EQ(t.Grant(b, 2, 1, kTrain0).worker, "b");
  ASSERT_TRUE(t.End(first.id).has_value());
  EXPECT_TRUE(t.HasIdle(a));
  EXPECT_EQ(t.LeaseIdsOf(2).size(), 1u);
  EXPECT_EQ(t.RemoveWorker("ab").size(), 0u);
  EXPECT_FALSE(t.HasIdle(a));
  EXPECT_FALSE(t.HasIdle(t.PoolId("never served")));
  EXPECT_EQ(t.AddWorker("c", "h3", {}).code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace btrl::scheduler
