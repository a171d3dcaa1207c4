#include "core/bo/latin_hypercube.h"

#include <gtest/gtest.h>

#include <vector>

namespace btrl::bo {
namespace {

TEST(LatinHypercubeTest, EveryStratumOfEveryDimensionHoldsExactlyOnePoint) {
  Rng rng(3);
  const int n = 10, dim = 4;
  const Eigen::MatrixXd P = LatinHypercube(n, dim, rng);
  ASSERT_EQ(P.rows(), dim);
  ASSERT_EQ(P.cols(), n);
  for (int d = 0; d < dim; ++d) {
    std::vector<int> count(n, 0);
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(P(d, i), 0.0);
      ASSERT_LT(P(d, i), 1.0);
      ++count[static_cast<int>(P(d, i) * n)];
    }
    for (int s = 0; s < n; ++s) EXPECT_EQ(count[s], 1) << "dimension " << d << " stratum " << s;
  }
}

TEST(LatinHypercubeTest, SameStreamGivesSameDesignAndOtherSeedsDiffer) {
  Rng a(11), b(11), c(12);
  const Eigen::MatrixXd A = LatinHypercube(10, 3, a);
  EXPECT_EQ(A, LatinHypercube(10, 3, b));
  EXPECT_NE(A, LatinHypercube(10, 3, c));
}

TEST(LatinHypercubeTest, ZeroPointsIsAnEmptyDesign) {
  Rng rng(1);
  EXPECT_EQ(LatinHypercube(0, 2, rng).cols(), 0);
}

}  // namespace
}  // namespace btrl::bo
