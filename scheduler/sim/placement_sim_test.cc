#include "scheduler/sim/cluster_sim.h"

#include <gtest/gtest.h>

namespace btrl::scheduler::sim {
namespace {

// 40 slots, 100 workers, 400 short runs, hosts failing every half hour on average, and 10% of the
// hosts failing at once when 30% of the runs are done.
SimOptions Small() {
  SimOptions o;
  o.learner_hosts = 10;
  o.slots_per_host = 4;
  o.worker_hosts = 20;
  o.workers_per_host = 5;
  o.runs = 400;
  o.episodes = 100;
  o.eval_every = 20;
  o.contexts = {1, 3, 5};
  o.validation = 5;
  o.checkpoint_every = 25;
  o.mtbf_h = 0.5;
  o.repair_s = 60;
  o.mass_at = 0.3;
  o.mass_repair_s = 120;
  return o;
}

std::string Violations(const SimReport& r) {
  std::string s;
  for (const std::string& v : r.violations) s += "\n  " + v;
  return s;
}

TEST(PlacementSimTest, EveryRunFinishesOnceWithBusySlotsThroughFailuresAndAMassFailure) {
  const StatusOr<SimReport> r = RunSimulation(Small());
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ(r->violation_count, 0u) << Violations(*r);
  EXPECT_EQ(r->runs_finished, 400);
  EXPECT_EQ(r->runs_finished_twice, 0);
  EXPECT_EQ(r->episodes_committed, r->episodes_expected) << "each training episode committed exactly once";
  EXPECT_GT(r->productive_steady, 0.95) << "steady-state share of live slot-time with an episode running";
  EXPECT_GT(r->occupied_steady, 0.97);
  EXPECT_GT(r->host_failures, r->mass_learner_hosts + r->mass_worker_hosts) << "random failures happened too";
  ASSERT_GE(r->mass_t, 0);
  EXPECT_EQ(r->mass_learner_hosts, 1);
  EXPECT_EQ(r->mass_worker_hosts, 2);
  EXPECT_GT(r->mass_runs, 0u);
  EXPECT_GE(r->mass_runs_replaced_s, 0) << "every run displaced by the mass failure was loaded again";
  EXPECT_GE(r->mass_leases_replaced_s, 0) << "every episode lost on the failed workers went out again";
  EXPECT_LT(r->makespan_s, 1.5 * r->ideal_s);
  EXPECT_GT(r->decisions, 0u);
}

TEST(PlacementSimTest, TheSameSeedGivesTheSameSimulation) {
  SimOptions o = Small();
  o.runs = 120;
  const StatusOr<SimReport> a = RunSimulation(o);
  const StatusOr<SimReport> b = RunSimulation(o);
  o.seed = 2;
  const StatusOr<SimReport> c = RunSimulation(o);
  ASSERT_TRUE(a.ok() && b.ok() && c.ok());
  EXPECT_EQ(a->makespan_s, b->makespan_s);
  EXPECT_EQ(a->events, b->events);
  EXPECT_EQ(a->decisions, b->decisions);
  EXPECT_EQ(a->host_failures, b->host_failures);
  EXPECT_NE(a->makespan_s, c->makespan_s);
}

TEST(PlacementSimTest, ASweepThatCannotFinishInTimeIsReportedNotPassed) {
  SimOptions o = Small();
  o.runs = 80;
  o.time_limit_factor = 0.5;  // half the ideal makespan: impossible
  const StatusOr<SimReport> r = RunSimulation(o);
  ASSERT_TRUE(r.ok());
  EXPECT_GT(r->violation_count, 0u);
  EXPECT_LT(r->runs_finished, 80);
}

TEST(PlacementSimTest, BadOptionsAreRefusedNamingTheField) {
  SimOptions o = Small();
  o.slots_per_host = 0;
  StatusOr<SimReport> r = RunSimulation(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("slots_per_host"), std::string::npos) << r.status();
  o = Small();
  o.contexts = {3, 0};
  r = RunSimulation(o);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("contexts"), std::string::npos) << r.status();
}

}  // namespace
}  // namespace btrl::scheduler::sim
