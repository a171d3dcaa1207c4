#include "core/bo/marginal_likelihood.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace btrl::bo {
namespace {

TEST(NegativeLogMarginalLikelihoodTest, MatchesADenseComputation) {
  const Eigen::MatrixXd X = (Eigen::MatrixXd::Random(2, 6).array() + 1) / 2;
  const Eigen::VectorXd y = Eigen::VectorXd::Random(6);
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector2d(0.3, 0.8);
  hp.signal_variance = 1.4;
  hp.noise_variance = 0.02;
  Eigen::MatrixXd K = Matern52Kernel(hp).Gram(X);
  K.diagonal().array() += hp.noise_variance;
  const double expected = 0.5 * y.dot(K.ldlt().solve(y)) + 0.5 * std::log(K.determinant()) +
                          3.0 * std::log(2 * M_PI);
  NegativeLogMarginalLikelihood nll(X, y);
  EXPECT_NEAR(nll(hp.Pack(), nullptr), expected, 1e-11);
  EXPECT_EQ(nll.evaluations(), 1);
}

TEST(NegativeLogMarginalLikelihoodTest, GradientMatchesFiniteDifferences) {
  const Eigen::MatrixXd X = (Eigen::MatrixXd::Random(3, 10).array() + 1) / 2;
  const Eigen::VectorXd y = Eigen::VectorXd::Random(10);
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector3d(0.2, 0.5, 2.0);
  hp.signal_variance = 0.7;
  hp.noise_variance = 1e-2;
  NegativeLogMarginalLikelihood nll(X, y);
  const Eigen::VectorXd p = hp.Pack();
  Eigen::VectorXd g;
  nll(p, &g);
  ASSERT_EQ(g.size(), 5);
  const double h = 1e-6;
  for (int i = 0; i < 5; ++i) {
    Eigen::VectorXd pp = p, pm = p;
    pp(i) += h;
    pm(i) -= h;
    const double fd = (nll(pp, nullptr) - nll(pm, nullptr)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i;
  }
}

TEST(NegativeLogMarginalLikelihoodTest, ALengthScalePriorAddsItsNegativeLogDensityAndGradient) {
  const Eigen::MatrixXd X = (Eigen::MatrixXd::Random(2, 8).array() + 1) / 2;
  const Eigen::VectorXd y = Eigen::VectorXd::Random(8);
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector2d(0.25, 1.5);
  hp.signal_variance = 1.1;
  hp.noise_variance = 1e-3;
  const Eigen::VectorXd p = hp.Pack();
  NegativeLogMarginalLikelihood ml(X, y), map(X, y, {.shape = 3.0, .rate = 6.0});
  // -log Gamma(l; 3, 6) up to a constant: -2 log l + 6 l, summed over the length scales.
  const double penalty = (-2 * std::log(0.25) + 6 * 0.25) + (-2 * std::log(1.5) + 6 * 1.5);
  EXPECT_NEAR(map(p, nullptr) - ml(p, nullptr), penalty, 1e-12);
  Eigen::VectorXd g;
  map(p, &g);
  const double h = 1e-6;
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd pp = p, pm = p;
    pp(i) += h;
    pm(i) -= h;
    const double fd = (map(pp, nullptr) - map(pm, nullptr)) / (2 * h);
    EXPECT_NEAR(g(i), fd, 1e-6 * std::max(1.0, std::abs(fd))) << "parameter " << i;
  }
}

TEST(NegativeLogMarginalLikelihoodTest, ASingularCovarianceIsEvaluatedWithACountedJitter) {
  Eigen::MatrixXd X = Eigen::MatrixXd::Constant(1, 3, 0.5);  // three identical points, no noise
  NegativeLogMarginalLikelihood nll(X, Eigen::Vector3d(1, 2, 3));
  GpHyperparameters hp;
  hp.length_scales = Eigen::VectorXd::Constant(1, 0.3);
  hp.noise_variance = 1e-300;
  EXPECT_TRUE(std::isfinite(nll(hp.Pack(), nullptr)));
  EXPECT_EQ(nll.jittered_evaluations(), 1);
  hp.noise_variance = 0.1;
  nll(hp.Pack(), nullptr);
  EXPECT_EQ(nll.jittered_evaluations(), 1);
}

}  // namespace
}  // namespace btrl::bo
