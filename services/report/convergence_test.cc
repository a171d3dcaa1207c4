// The convergence detector on constructed curves. The first three tests are the cases of
// services/train/learning_curve_test.cc: the two implementations must agree (convergence.h).
#include "services/report/convergence.h"

#include <gtest/gtest.h>

namespace btrl::report {
namespace {

std::vector<CurveSample> Curve(std::vector<double> values, int every = 20) {
  std::vector<CurveSample> c;
  for (size_t i = 0; i < values.size(); ++i) c.push_back({static_cast<int>(i) * every, values[i]});
  return c;
}

TEST(ReportConvergenceTest, FirstPointWithUnderTwoPercentGainOverTheLast150Episodes) {
  auto c = Curve({100, 500, 900, 1200, 1500, 1800, 2000, 2100, 2150, 2180, 2190, 2200, 2205});
  EXPECT_EQ(ConvergenceEpisode(c), std::nullopt);
  c = Curve({100, 500, 900, 1200, 1500, 1800, 2000, 2100, 2150, 2180, 2190, 2200, 2205, 2210, 2212,
             2213, 2214, 2215, 2216});
  // e = 340 (2215) vs 180 (2180): 1.6% < 2%; e = 320 (2214) vs 160 (2150): 2.98%.
  EXPECT_EQ(ConvergenceEpisode(c), 340);
}

TEST(ReportConvergenceTest, AnEarlyDipIsNotConvergence) {
  auto c = Curve({300, 300, -500, -480, -450, -430, -300, 100, 400, -10, 500, 1300, 1600, 1900,
                  2000, 2100, 2150, 2200, 2210, 2215, 2220, 2222, 2224, 2226, 2228, 2229});
  EXPECT_EQ(ConvergenceEpisode(c), 500);
}

TEST(ReportConvergenceTest, NeedsAtLeastOneFullWindow) {
  EXPECT_EQ(ConvergenceEpisode(Curve({1000, 1000, 1000})), std::nullopt);
  EXPECT_EQ(ConvergenceEpisode(Curve({1000, 1000, 1000, 1000, 1000, 1000, 1000, 1000, 1000})), 160);
}

TEST(ReportConvergenceTest, NegativeCurvesImproveRelativeToTheirMagnitude) {
  // From -1000 to -990 over 160 episodes is +1% of |-1000|: converged at the first full window.
  EXPECT_EQ(ConvergenceEpisode(Curve({-1000, -998, -996, -995, -994, -993, -992, -991, -990})), 160);
  // From -1000 to -500 is +50%: not converged.
  EXPECT_EQ(ConvergenceEpisode(Curve({-1000, -900, -800, -700, -650, -600, -550, -520, -500})),
            std::nullopt);
}

TEST(ReportConvergenceTest, AZeroReferenceNeverConverges) {
  EXPECT_EQ(ConvergenceEpisode(Curve({0, 0, 0, 0, 0, 0, 0, 0, 0, 0})), std::nullopt);
}

TEST(ReportConvergenceTest, UnevenSpacingUsesTheLatestPointAtLeastAWindowBack) {
  // Points at 0, 100, 140, 300: at 300 the reference is 140 (the latest <= 150), best 1500 vs
  // 1510 is +0.7%; against episode 0 (1000) it would be +51%.
  std::vector<CurveSample> c = {{0, 1000}, {100, 1200}, {140, 1500}, {300, 1510}};
  EXPECT_EQ(ConvergenceEpisode(c), 300);
  // A custom window and threshold.
  // At 100 the reference is 0: 1200 vs 1000 is +20% < 30%.
  EXPECT_EQ(ConvergenceEpisode(c, 100, 0.30), 100);
}

TEST(ReportConvergenceTest, EmptyAndSinglePointCurvesDoNotConverge) {
  EXPECT_EQ(ConvergenceEpisode({}), std::nullopt);
  EXPECT_EQ(ConvergenceEpisode({{0, 5}}), std::nullopt);
}

}  // namespace
}  // namespace btrl::report
