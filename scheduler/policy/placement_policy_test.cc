#include "scheduler/policy/placement_policy.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>

namespace btrl::scheduler {
namespace {

// 4 training episodes, no curve, checkpoints are offered by the test, 1 validation context.
RunShape Shape(int64_t episodes = 4) { return {.episodes = episodes, .eval_every = 0, .num_training = 1, .num_validation = 1}; }

// "w<i>" (appending: GCC 12 warns falsely on "literal" + std::string).
std::string WorkerId(int i) { return std::string("w").append(std::to_string(i)); }

TrainResult Train(int64_t e) { return {.episode = e, .outcome = "timeout"}; }

// Confirms every placement as loaded, the way a learner's status does.
void LoadAll(PlacementPolicy& p, const Decisions& d) {
  for (const PlaceDecision& pl : d.placements) ASSERT_TRUE(p.RunLoaded(pl.run, pl.epoch));
}

TEST(PlacementPolicyTest, FillsEverySlotWhileRunsWaitAndHandsOutWorkOnlyOnceLoaded) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 2).ok());
  ASSERT_TRUE(p.AddLearner("l2", "h2", 2).ok());
  for (int w = 0; w < 3; ++w) ASSERT_TRUE(p.AddWorker(WorkerId(w), "wh").ok());
  for (int64_t r = 1; r <= 6; ++r) ASSERT_TRUE(p.AddRun(r, Shape()).ok());
  const Decisions d = p.Decide();
  ASSERT_EQ(d.placements.size(), 4u);
  EXPECT_EQ(d.placements[0].run, 1);
  EXPECT_EQ(d.placements[3].run, 4);
  EXPECT_TRUE(d.assignments.empty()) << "no learner confirmed a placement yet";
  EXPECT_EQ(p.pending_runs(), 2u);
  EXPECT_EQ(p.slots().free_slots(), 0);
  LoadAll(p, d);
  const Decisions d2 = p.Decide();
  EXPECT_TRUE(d2.placements.empty());
  ASSERT_EQ(d2.assignments.size(), 3u) << "three workers, four runs with a training episode each";
  EXPECT_EQ(p.leases().idle(), 0u);
}

TEST(PlacementPolicyTest, ALostLearnerHostSendsItsRunsBackToTheirCheckpointAheadOfFreshRuns) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddLearner("l2", "h2", 1).ok());
  ASSERT_TRUE(p.AddWorker("w1", "wh").ok());
  ASSERT_TRUE(p.AddWorker("w2", "wh").ok());
  ASSERT_TRUE(p.AddRun(1, Shape()).ok());
  ASSERT_TRUE(p.AddRun(2, Shape()).ok());
  ASSERT_TRUE(p.AddRun(3, Shape()).ok());  // fresh, waits
  const Decisions placed = p.Decide();
  ASSERT_EQ(placed.placements.size(), 2u);
  LoadAll(p, placed);
  const std::string host_of_1 = *p.LearnerOf(1) == "l1" ? "h1" : "h2";
  uint64_t epoch[3] = {0, placed.placements[0].epoch, placed.placements[1].epoch};
  // The lease each run has out now, as Decide hands them out.
  std::map<int64_t, Lease> out;
  std::vector<PlaceDecision> placed_later;
  auto decide = [&] {
    const Decisions d = p.Decide();
    for (const Lease& l : d.assignments) out[l.run] = l;
    placed_later.insert(placed_later.end(), d.placements.begin(), d.placements.end());
  };
  decide();
  // Run 1: episodes 0, 1 back and checkpoint 2 committed; episode 2 back uncommitted; 3 out.
  for (int64_t e = 0; e < 3; ++e) {
    ASSERT_EQ(out.at(1).item.episode, e);
    ASSERT_TRUE(p.CompleteTrain(out.at(1).id, Train(e)).accepted);
    if (e == 1) {
      EXPECT_EQ(p.OfferCheckpoint(1, epoch[1], {.episodes_done = 2}).commits.size(), 1u);
    }
    decide();
  }
  EXPECT_EQ(p.Progress(1)->train_done(), 3);
  const Displaced lost = p.LoseHost(host_of_1);
  EXPECT_EQ(lost.runs, std::vector<int64_t>{1});
  ASSERT_EQ(lost.leases.size(), 1u) << "episode 3's lease ends; the caller cancels it at its worker";
  EXPECT_EQ(lost.leases[0].item.episode, 3);
  EXPECT_EQ(p.Progress(1)->train_done(), 2) << "rewound to the committed checkpoint";
  EXPECT_EQ(p.Progress(1)->committed(), 2);
  EXPECT_FALSE(p.OfferCheckpoint(1, epoch[1], {.episodes_done = 4}).accepted) << "the old placement is gone";
  EXPECT_FALSE(p.CompleteTrain(lost.leases[0].id, Train(3)).accepted) << "a late result of the lost placement";
  EXPECT_TRUE(p.Decide().placements.empty()) << "no free slot yet";
  // Run 2's training ends: its slot goes to the displaced run 1, not to the fresh run 3, while run 2
  // stays on its learner for its validation.
  for (int64_t e = 0; e < 4; ++e) {
    ASSERT_EQ(out.at(2).item.episode, e);
    ASSERT_TRUE(p.CompleteTrain(out.at(2).id, Train(e)).accepted);
    decide();
  }
  ASSERT_EQ(placed_later.size(), 1u);
  EXPECT_EQ(placed_later[0].run, 1);
  EXPECT_EQ(placed_later[0].resume_episode, 2);
  EXPECT_TRUE(p.IsPlaced(2));
  ASSERT_TRUE(p.OfferCheckpoint(2, epoch[2], {.episodes_done = 4}).accepted);
  decide();
  ASSERT_EQ(out.at(2).item.kind, WorkKind::kEvalValidation);
  const Settlement done = p.CompleteEval(out.at(2).id, {0, 1.0, "success", 3});
  ASSERT_TRUE(done.finished.has_value());
  EXPECT_EQ(p.finished_runs(), 1u);
  EXPECT_TRUE(p.Decide().placements.empty()) << "the slot run 2 gave back is taken already";
  EXPECT_EQ(p.pending_runs(), 1u);
  EXPECT_TRUE(p.IsPlaced(1));
  EXPECT_FALSE(p.IsPlaced(3));
}

TEST(PlacementPolicyTest, ALearnerHostThatComesBackGetsWorkAgain) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 2).ok());
  ASSERT_TRUE(p.AddLearner("l2", "h2", 2).ok());
  for (int64_t r = 1; r <= 6; ++r) ASSERT_TRUE(p.AddRun(r, Shape()).ok());
  p.Decide();
  EXPECT_EQ(p.LoseHost("h1").runs.size(), 2u);
  EXPECT_TRUE(p.Decide().placements.empty()) << "l2 is full";
  EXPECT_EQ(p.pending_runs(), 4u);
  ASSERT_TRUE(p.AddLearner("l1", "h1", 2).ok());
  const Decisions d = p.Decide();
  ASSERT_EQ(d.placements.size(), 2u);
  for (const PlaceDecision& pl : d.placements) EXPECT_EQ(pl.learner, "l1");
  EXPECT_EQ(p.slots().free_slots(), 0);
}

TEST(PlacementPolicyTest, ALostWorkerHostsEpisodesGoToOtherWorkersAndItsLateResultsAreRefused) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddWorker("a", "A").ok());
  ASSERT_TRUE(p.AddRun(1, Shape()).ok());
  LoadAll(p, p.Decide());
  const Decisions d = p.Decide();
  ASSERT_EQ(d.assignments.size(), 1u);
  const Lease first = d.assignments[0];
  EXPECT_EQ(first.worker, "a");
  ASSERT_TRUE(p.AddWorker("b", "B").ok());
  EXPECT_TRUE(p.Decide().assignments.empty()) << "episode 0 is out; training is sequential";
  const Displaced lost = p.LoseHost("A");
  EXPECT_TRUE(lost.runs.empty());
  ASSERT_EQ(lost.leases.size(), 1u);
  const Decisions again = p.Decide();
  ASSERT_EQ(again.assignments.size(), 1u);
  EXPECT_EQ(again.assignments[0].worker, "b");
  EXPECT_EQ(again.assignments[0].item, first.item) << "the same episode, handed out again";
  EXPECT_FALSE(p.CompleteTrain(first.id, Train(0)).accepted);
  EXPECT_TRUE(p.CompleteTrain(again.assignments[0].id, Train(0)).accepted);
  EXPECT_FALSE(p.CompleteTrain(again.assignments[0].id, Train(0)).accepted) << "a duplicate is refused";
  EXPECT_EQ(p.counters().rejected, 2u);
}

TEST(PlacementPolicyTest, EvaluationWorkGoesOutBeforeTrainingAndInParallel) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 2).ok());
  for (int w = 0; w < 4; ++w) ASSERT_TRUE(p.AddWorker(WorkerId(w), "wh").ok());
  ASSERT_TRUE(p.AddRun(1, {.episodes = 4, .eval_every = 2, .num_training = 3, .num_validation = 1}).ok());
  LoadAll(p, p.Decide());
  const Decisions d = p.Decide();
  ASSERT_EQ(d.assignments.size(), 4u);
  EXPECT_EQ(d.assignments[0].item.kind, WorkKind::kEvalCurve);
  EXPECT_EQ(d.assignments[1].item.kind, WorkKind::kEvalCurve);
  EXPECT_EQ(d.assignments[2].item.kind, WorkKind::kEvalCurve);
  EXPECT_EQ(d.assignments[3].item.kind, WorkKind::kTrain);
}

TEST(PlacementPolicyTest, AFailedEpisodeIsHandedOutAgain) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddWorker("w", "wh").ok());
  ASSERT_TRUE(p.AddRun(1, Shape()).ok());
  LoadAll(p, p.Decide());
  const Lease l = p.Decide().assignments.at(0);
  ASSERT_EQ(p.FailLease(l.id).leases.size(), 1u);
  EXPECT_TRUE(p.FailLease(l.id).leases.empty()) << "a lease ends once";
  const Decisions d = p.Decide();
  ASSERT_EQ(d.assignments.size(), 1u);
  EXPECT_EQ(d.assignments[0].item, l.item);
}

TEST(PlacementPolicyTest, RefusesBadRunsNamingTheRunAndTheField) {
  PlacementPolicy p;
  Status s = p.AddRun(9, {.episodes = 0});
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("run 9"), std::string::npos);
  EXPECT_NE(s.message().find("episodes"), std::string::npos);
  EXPECT_FALSE(p.AddRun(9, Shape(4), 5).ok()) << "committed past the end";
  ASSERT_TRUE(p.AddRun(9, Shape()).ok());
  EXPECT_EQ(p.AddRun(9, Shape()).code(), StatusCode::kAlreadyExists);
  EXPECT_EQ(p.pending_runs(), 1u) << "a refused run changes nothing";
}

TEST(PlacementPolicyTest, ARunResumingFromTheDatabaseIsPlacedBeforeFreshRuns) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddRun(1, Shape()).ok());
  ASSERT_TRUE(p.AddRun(2, Shape(), 2).ok());
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  const Decisions d = p.Decide();
  ASSERT_EQ(d.placements.size(), 1u);
  EXPECT_EQ(d.placements[0].run, 2);
  EXPECT_EQ(d.placements[0].resume_episode, 2);
}

TEST(PlacementPolicyTest, EachPoolsEpisodesGoOnlyToItsWorkersAndOneExhaustedPoolBlocksNoOther) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 3).ok());
  ASSERT_TRUE(p.AddWorker("sim1", "wh", {"obstacle2d", "pivoting-sim"}).ok());
  ASSERT_TRUE(p.AddWorker("robot", "cell", {"pivoting-hw"}).ok());
  ASSERT_TRUE(p.AddRun(1, Shape(), 0, {}, "pivoting-hw").ok());
  ASSERT_TRUE(p.AddRun(2, Shape(), 0, {}, "obstacle2d").ok());
  ASSERT_TRUE(p.AddRun(3, Shape(), 0, {}, "pivoting-sim").ok());
  LoadAll(p, p.Decide(1.0));
  const Decisions d = p.Decide(2.0);
  ASSERT_EQ(d.assignments.size(), 2u);
  std::map<std::string, int64_t> run_of;
  for (const Lease& l : d.assignments) {
    run_of[l.worker] = l.run;
    EXPECT_EQ(l.granted_at, 2.0);
  }
  EXPECT_EQ(run_of.at("robot"), 1) << "the robot gets its task's episode, and only that";
  EXPECT_NE(run_of.at("sim1"), 1);
  EXPECT_EQ(p.leases().LeaseOf("robot")->run, 1);
  // The simulation worker's next episode goes to the other simulated run (pools in turn).
  const int64_t first = run_of.at("sim1");
  ASSERT_TRUE(p.CompleteTrain(p.leases().LeaseOf("sim1")->id, Train(0)).accepted);
  const Decisions d2 = p.Decide(3.0);
  ASSERT_EQ(d2.assignments.size(), 1u);
  EXPECT_EQ(d2.assignments[0].worker, "sim1");
  EXPECT_EQ(d2.assignments[0].run, first == 2 ? 3 : 2);
  EXPECT_EQ(p.AddWorker("w", "wh", {}).code(), StatusCode::kInvalidArgument) << "a worker serving nothing";
}

TEST(PlacementPolicyTest, APoolNobodyTakesFromKeepsABoundedIdleQueue) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddWorker("w", "wh", {"a", "b"}).ok());  // no run of pool b, ever
  ASSERT_TRUE(p.AddRun(1, Shape(100000), 0, {}, "a").ok());
  LoadAll(p, p.Decide());
  for (int64_t e = 0; e < 5000; ++e) {
    const Decisions d = p.Decide();
    ASSERT_EQ(d.assignments.size(), 1u);
    ASSERT_TRUE(p.CompleteTrain(d.assignments[0].id, Train(e)).accepted);
  }
  EXPECT_LT(p.leases().idle_entries(), 200u);
}

TEST(PlacementPolicyTest, ARunWhoseTrainingIsOverGivesItsSlotToTheNextRunWhileItsEvaluationsRun) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddWorker("w", "wh").ok());
  ASSERT_TRUE(p.AddRun(1, Shape(2)).ok());
  ASSERT_TRUE(p.AddRun(2, Shape(2)).ok());
  const Decisions first = p.Decide();
  ASSERT_EQ(first.placements.size(), 1u);
  LoadAll(p, first);
  for (int64_t e = 0; e < 2; ++e) {
    const Decisions d = p.Decide();
    ASSERT_EQ(d.assignments.size(), 1u);
    ASSERT_TRUE(p.CompleteTrain(d.assignments[0].id, Train(e)).accepted);
  }
  ASSERT_TRUE(p.OfferCheckpoint(1, first.placements[0].epoch, {.episodes_done = 2}).accepted);
  const Decisions d = p.Decide();
  ASSERT_EQ(d.placements.size(), 1u) << "run 1 only evaluates now: its slot takes run 2";
  EXPECT_EQ(d.placements[0].run, 2);
  EXPECT_EQ(*p.LearnerOf(1), "l1");
  ASSERT_EQ(d.assignments.size(), 1u);
  EXPECT_EQ(d.assignments[0].item.kind, WorkKind::kEvalValidation);
  const Settlement done = p.CompleteEval(d.assignments[0].id, {0, 1.0, "success", 3});
  ASSERT_TRUE(done.finished.has_value());
  EXPECT_EQ(done.learner, "l1");
  EXPECT_EQ(p.slots().free_slots(), 0) << "run 2 holds the one slot";
}

TEST(PlacementPolicyTest, WithAWindowOfTwoALostTrainingEpisodeEndsTheLeaseAheadOfIt) {
  PlacementPolicy p({.lease_id_salt = uint64_t{7} << 32});
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddWorker("w1", "a").ok());
  ASSERT_TRUE(p.AddWorker("w2", "b").ok());
  RunShape shape = Shape(6);
  shape.train_window = 2;
  ASSERT_TRUE(p.AddRun(1, shape).ok());
  LoadAll(p, p.Decide());
  const Decisions d = p.Decide();
  ASSERT_EQ(d.assignments.size(), 2u);
  EXPECT_EQ(d.assignments[0].item.episode, 0);
  EXPECT_EQ(d.assignments[1].item.episode, 1);
  EXPECT_EQ(d.assignments[0].id >> 32, 7u) << "lease ids carry the salt";
  // Episode 0's worker fails: episode 1's lease ends too, and both go out again in order.
  const Displaced failed = p.FailLease(d.assignments[0].id);
  ASSERT_EQ(failed.leases.size(), 2u);
  EXPECT_EQ(failed.leases[0].id, d.assignments[0].id);
  EXPECT_EQ(failed.leases[1].id, d.assignments[1].id);
  const Decisions again = p.Decide();
  ASSERT_EQ(again.assignments.size(), 2u);
  EXPECT_EQ(again.assignments[0].item.episode, 0);
  EXPECT_EQ(again.assignments[1].item.episode, 1);
  // Losing the worker of the episode ahead ends nothing else.
  const std::string ahead_worker = again.assignments[1].worker;
  const Displaced lost = p.LoseWorker(ahead_worker);
  ASSERT_EQ(lost.leases.size(), 1u);
  EXPECT_EQ(lost.leases[0].item.episode, 1);
  // Losing episode 0's worker now, with nothing ahead out, ends only its own lease.
  ASSERT_TRUE(p.AddWorker(ahead_worker, "c").ok());
  const Decisions third = p.Decide();
  ASSERT_EQ(third.assignments.size(), 1u);
  EXPECT_EQ(third.assignments[0].item.episode, 1);
  const Displaced both = p.LoseWorker(again.assignments[0].worker);
  ASSERT_EQ(both.leases.size(), 2u) << "episode 0 back, so episode 1 ahead of it ends";
  EXPECT_EQ(both.leases[1].item.episode, 1);
}

TEST(PlacementPolicyTest, ARemovedRunCanBeAddedAgainFromItsCheckpoint) {
  PlacementPolicy p;
  ASSERT_TRUE(p.AddLearner("l1", "h1", 1).ok());
  ASSERT_TRUE(p.AddWorker("w", "wh").ok());
  ASSERT_TRUE(p.AddRun(1, Shape()).ok());
  LoadAll(p, p.Decide());
  const Lease l = p.Decide().assignments.at(0);
  const std::vector<Lease> ended = p.RemoveRun(1);
  ASSERT_EQ(ended.size(), 1u);
  EXPECT_EQ(ended[0].id, l.id);
  EXPECT_EQ(p.slots().free_slots(), 1);
  EXPECT_EQ(p.unfinished_runs(), 0u);
  ASSERT_TRUE(p.AddRun(1, Shape(), 0).ok()) << "a stopped sweep resumed";
  EXPECT_EQ(p.Decide().placements.size(), 1u);
}

}  // namespace
}  // namespace btrl::scheduler
