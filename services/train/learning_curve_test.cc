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

TEST(ConvergenceEpisodeTest, NeedsAtLeastOneFullWindow) {
  EXPECT_EQ(ConvergenceEpisode(Curve({1000, 1000, 1000})), std::nullopt);
  EXPECT_EQ(ConvergenceEpisode(Curve({1000, 1000, 1000, 1000, 1000, 1000, 1000, 1000, 1000})), 160);
}

}  // namespace
}  // namespace btrl::train
