#include "core/bo/jittered_cholesky.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btrl::bo {
namespace {

TEST(JitteredCholeskyTest, APositiveDefiniteMatrixGetsNoJitter) {
  Eigen::Matrix2d K;
  K << 2.0, 0.5, 0.5, 1.0;
  Eigen::LLT<Eigen::MatrixXd> llt;
  const JitteredCholeskyResult r = JitteredCholesky(K, 2.0, &llt);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(r.jitter, 0.0);
  EXPECT_EQ(r.attempts, 1);
  const Eigen::MatrixXd L = llt.matrixL();
  EXPECT_TRUE((L * L.transpose()).isApprox(Eigen::MatrixXd(K), 1e-14));
}

TEST(JitteredCholeskyTest, ASingularMatrixGetsTheSmallestSufficientJitter) {
  const Eigen::MatrixXd K = Eigen::MatrixXd::Ones(3, 3);  // rank one: duplicate points, no noise
  Eigen::LLT<Eigen::MatrixXd> llt;
  const JitteredCholeskyResult r = JitteredCholesky(K, 1.0, &llt);
  EXPECT_TRUE(r.ok);
  EXPECT_GE(r.jitter, 1e-10);
  EXPECT_LE(r.jitter, 1e-2);
  EXPECT_GT(r.attempts, 1);
  EXPECT_GE(llt.matrixLLT().diagonal().array().square().minCoeff(), MinCholeskyPivot(1.0));
}

TEST(JitteredCholeskyTest, ANonFiniteMatrixFails) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Identity(2, 2);
  K(0, 0) = std::nan("");
  Eigen::LLT<Eigen::MatrixXd> llt;
  EXPECT_FALSE(JitteredCholesky(K, 1.0, &llt).ok);
}

}  // namespace
}  // namespace btrl::bo
