#include "services/config/run_spec.h"

#include <gtest/gtest.h>

#include "services/config/sweep_config.h"

namespace btrl::config {
namespace {

TEST(RunSpecTest, ExpandsMethodsThenContextsThenKThenSeeds) {
  auto c = ParseSweepConfig(
      "task: \"obstacle2d-forbidden\" methods: [\"bt-sac\", \"bt-sac-episode\"] num_contexts: [20, 5] "
      "num_actions: [4, 3] num_seeds: 2 base_seed: 100",
      "x");
  ASSERT_TRUE(c.ok()) << c.status();
  auto runs = ExpandRuns(*c);
  ASSERT_TRUE(runs.ok()) << runs.status();
  ASSERT_EQ(runs->size(), 2u * 2u * 2u * 2u);
  const std::string t = "obstacle2d-forbidden";
  EXPECT_EQ((*runs)[0], (RunSpec{t, "bt-sac", 20, 4, 0, 100}));
  EXPECT_EQ((*runs)[1], (RunSpec{t, "bt-sac", 20, 4, 1, 101}));
  EXPECT_EQ((*runs)[2], (RunSpec{t, "bt-sac", 20, 3, 0, 100}));
  EXPECT_EQ((*runs)[4], (RunSpec{t, "bt-sac", 5, 4, 0, 100}));
  EXPECT_EQ((*runs)[8], (RunSpec{t, "bt-sac-episode", 20, 4, 0, 100}));
  EXPECT_EQ((*runs)[15], (RunSpec{t, "bt-sac-episode", 5, 3, 1, 101}));
}

TEST(RunSpecTest, Table1SweepHasOneHundredRunsWithDefaultSeedsAndK) {
  auto c = ParseSweepConfig("task: \"obstacle2d\" methods: [\"bt-sac\", \"sac\"] num_contexts: [1, 5, 10, 20, 30]", "t1");
  auto runs = ExpandRuns(*c);
  ASSERT_TRUE(runs.ok()) << runs.status();
  EXPECT_EQ(runs->size(), 100u);
  EXPECT_EQ(runs->back(), (RunSpec{"obstacle2d", "sac", 30, 3, 9, 9}));
}

TEST(RunSpecTest, InvalidConfigIsRefusedWithTheFieldNamed) {
  auto c = ParseSweepConfig("task: \"obstacle2d\" methods: \"bt-sac\" num_contexts: 0", "x");
  auto runs = ExpandRuns(*c);
  EXPECT_EQ(runs.status().message(), "num_contexts[0]: 0 is out of range; allowed 1..1000");
}

}  // namespace
}  // namespace btrl::config
