#include "core/tasks/context.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/tasks/obstacle2d_rules.h"

namespace btrl::tasks {
namespace {

TEST(LatinHypercubeTest, PutsExactlyOnePointInEveryStratumOfEveryDimension) {
  const ContextSpace& space = obstacle2d::Space();
  Rng rng(42);
  const int n = 20;
  auto pts = space.LatinHypercube(n, rng);
  ASSERT_EQ(pts.size(), 20u);
  for (int d = 0; d < space.size(); ++d) {
    std::vector<int> count(n, 0);
    for (const auto& p : pts) {
      const auto& dim = space.dims()[d];
      const int stratum = static_cast<int>((p[d] - dim.lo) / (dim.hi - dim.lo) * n);
      ASSERT_GE(stratum, 0);
      ASSERT_LT(stratum, n);
      count[stratum]++;
    }
    EXPECT_TRUE(std::all_of(count.begin(), count.end(), [](int c) { return c == 1; })) << "dim " << d;
  }
  for (const auto& p : pts) EXPECT_TRUE(space.Validate(p).ok());
}

TEST(LatinHypercubeTest, SameSeedSameSetDifferentSeedDifferentSet) {
  const ContextSpace& space = obstacle2d::Space();
  Rng a(1), b(1), c(2);
  EXPECT_EQ(space.LatinHypercube(5, a), space.LatinHypercube(5, b));
  EXPECT_NE(space.LatinHypercube(5, a), space.LatinHypercube(5, c));
}

TEST(ContextSpaceTest, ValidateNamesTheDimensionOutOfRange) {
  const ContextSpace& space = obstacle2d::Space();
  Status s = space.Validate({0.2, 0.5, 0.4});
  EXPECT_EQ(s.code(), StatusCode::kOutOfRange);
  EXPECT_NE(s.message().find("w_o = 0.5 is outside [0.05, 0.3]"), std::string::npos) << s;
  EXPECT_FALSE(space.Validate({0.2, 0.1}).ok());
  EXPECT_FALSE(space.Validate({std::nan(""), 0.1, 0.4}).ok());
}

}  // namespace
}  // namespace btrl::tasks
