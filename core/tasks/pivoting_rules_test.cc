#include "core/tasks/pivoting_rules.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace btrl::tasks::pivoting {
namespace {

using ::testing::HasSubstr;

TEST(PivotingRulesTest, MassesRiseLinearlyFromFifteenToEightySevenGrams) {
  EXPECT_DOUBLE_EQ(BoxMass(0.122), 0.015);
  EXPECT_DOUBLE_EQ(BoxMass(0.205), 0.087);
  EXPECT_NEAR(BoxMass(0.1635), 0.051, 1e-12);
}

TEST(PivotingRulesTest, BoxesAreLookedUpByLength) {
  EXPECT_EQ(*BoxIndex(0.122), 0);
  EXPECT_EQ(*BoxIndex(0.155), 8);
  EXPECT_EQ(*BoxIndex(0.205), 15);
  auto missing = BoxIndex(0.150);
  EXPECT_EQ(missing.status().code(), StatusCode::kInvalidArgument);
  EXPECT_THAT(missing.status().message(), HasSubstr("0.152"));
}

TEST(PivotingRulesTest, TrainingSetsAreTheSpecsBoxes) {
  auto pi_i = TrainingContexts("pi_i");
  ASSERT_TRUE(pi_i.ok());
  ASSERT_EQ(pi_i->size(), 4u);
  EXPECT_EQ((*pi_i)[1][0], 0.147);
  EXPECT_EQ((*TrainingContexts("pi_el"))[0][0], 0.178);
  EXPECT_FALSE(TrainingContexts("pi").ok());
  EXPECT_EQ(AllBoxes().size(), 16u);
  for (const TrainingSet& s : TrainingSets()) {
    for (double l : s.lengths) EXPECT_TRUE(BoxIndex(l).ok()) << s.name << " " << l;
  }
}

TEST(PivotingRulesTest, MotionRewardPeaksAtXFourAndPenalisesShortMotions) {
  EXPECT_DOUBLE_EQ(GoalReward(kGoalX), kGoalWeight);
  EXPECT_NEAR(GoalReward(kGoalX - kGoalSigma), kGoalWeight * std::exp(-0.5), 1e-12);
  EXPECT_DOUBLE_EQ(MotionReward(kGoalX, 0.05), kGoalWeight);
  EXPECT_DOUBLE_EQ(MotionReward(kGoalX, 0.005), kGoalWeight + kShortPenalty);
}

TEST(PivotingRulesTest, ADropIsAFallBackAfterALift) {
  const double deg = M_PI / 180;
  EXPECT_FALSE(BoxDropped(5 * deg, 0));          // never lifted
  EXPECT_FALSE(BoxDropped(50 * deg, 35 * deg));  // still held
  EXPECT_TRUE(BoxDropped(50 * deg, 30 * deg));
  EXPECT_TRUE(Succeeded(kGoalX, 85 * deg, false));
  EXPECT_FALSE(Succeeded(kGoalX, 79 * deg, false));
  EXPECT_FALSE(Succeeded(kGoalX + 0.02, 90 * deg, false));
  EXPECT_FALSE(Succeeded(kGoalX, 90 * deg, true));
}

}  // namespace
}  // namespace btrl::tasks::pivoting
