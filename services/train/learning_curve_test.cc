#include "services/train/learning_curve.h"

#include <gtest/gtest.h>

namespace btrl::train {
namespace {

std::vector<CurvePoint> Curve(std::vector<double> values, int every = 20) {
  std::vector<CurvePoint> c;
  for (size_t i = 0; i < values.size(); ++i) c.push_back({static_cast<int>(i) * every, values[i]});
  return c;
}

TEST(ConvergenceEpisodeTest, FirstPointWithUnderTwoPercentGainOverTheLast150Episodes) {
  // Points every 20 episodes; the reference of episode e is the latest point <= e - 150.
  auto c = Curve({100, 500, 900, 1200, 1500, 1800, 2000, 2100, 2150, 2180, 2190, 2200, 2205});
  // e = 160 vs 0: huge gain ... e = 220 (2190) vs 60 (1200): 82%; e = 240 (2205) vs 80 (1500).
  EXPECT_EQ(ConvergenceEpisode(c), std::nullopt);
  c = Curve({100, 500, 900, 1200, 1500, 1800, 2000, 2100, 2150, 2180, 2190, 2200, 2205, 2210, 2212,
             2213, 2214, 2215, 2216});
  // e = 340 (2215) vs 180 (2180): 1.6% < 2%; e = 320 (2214) vs 160 (2150): 2.98%.
  EXPECT_EQ(ConvergenceEpisode(c), 340);
}

TEST(ConvergenceEpisodeTest, AnEarlyDipIsNotConvergence) {
  // The untrained policy scores 300, exploration drops it to -500, then it learns.
  auto c = Curve({300, 300, -500, -480, -450, -430, -300, 100, 400, -10, 500, 1300, 1600, 1900,
                  2000, 2100, 2150, 2200, 2210, 2215, 2220, 2222, 2224, 2226, 2228, 2229});
  // Raw, episode 180 (-10) vs episode 20 (300) would be a -103% "improvement".
  const auto e = ConvergenceEpisode(c);
  ASSERT_TRUE(e.has_value());
  // Episode 500: best 2229 vs best 2200 at episode 340 (the latest <= 350) is +1.3%; at 480 the
  // gain over episode 320 (2150) was still 3.6%.
  EXPECT_EQ(*e, 500);
}

TEST(ConvergenceEpisodeTest, NeedsAtLeastOneFullWindow) {
  EXPECT_EQ(ConvergenceEpisode(Curve({1000, 1000, 1000})), std::nullopt);
  EXPECT_EQ(ConvergenceEpisode(Curve({1000, 1000, 1000, 1000, 1000, 1000, 1000, 1000, 1000})), 160);
}

}  // namespace
}  // namespace btrl::train
