#include "core/bo/matern52_kernel.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btrl::bo {
namespace {

GpHyperparameters Hp(std::initializer_list<double> ls, double s2, double noise = 0.0) {
  GpHyperparameters hp;
  hp.length_scales.resize(static_cast<Eigen::Index>(ls.size()));
  int i = 0;
  for (double l : ls) hp.length_scales(i++) = l;
  hp.signal_variance = s2;
  hp.noise_variance = noise;
  return hp;
}

TEST(Matern52KernelTest, MatchesTheClosedFormAtUnitScaledDistance) {
  const Matern52Kernel k(Hp({2.0, 0.5}, 1.7));
  Eigen::Vector2d a(0.0, 0.0), b(2.0 * 0.6, 0.5 * 0.8);  // scaled distance sqrt(0.36 + 0.64) = 1
  const double s5 = std::sqrt(5.0);
  EXPECT_NEAR(k(a, b), 1.7 * (1 + s5 + 5.0 / 3.0) * std::exp(-s5), 1e-14);
  EXPECT_DOUBLE_EQ(k(a, a), 1.7);
}

TEST(Matern52KernelTest, GramIsSymmetricWithSignalVarianceOnTheDiagonal) {
  const Matern52Kernel k(Hp({0.3, 0.4, 0.5}, 2.0));
  Eigen::MatrixXd X = Eigen::MatrixXd::Random(3, 6);
  const Eigen::MatrixXd K = k.Gram(X);
  EXPECT_TRUE(K.isApprox(K.transpose(), 0.0));
  for (int i = 0; i < 6; ++i) EXPECT_EQ(K(i, i), 2.0);
  EXPECT_NEAR(K(1, 4), k(X.col(1), X.col(4)), 1e-15);
  EXPECT_TRUE(k.Cross(X, X).isApprox(K, 1e-14));
}

TEST(Matern52KernelTest, JacobianMatchesFiniteDifferences) {
  const Matern52Kernel k(Hp({0.3, 0.7}, 1.3));
  Eigen::MatrixXd X(2, 3);
  X << 0.1, 0.5, 0.9, 0.2, 0.4, 0.45;
  const Eigen::Vector2d x(0.45, 0.35);
  Eigen::MatrixXd J;
  k.CrossWithJacobian(X, x, &J);
  const double h = 1e-6;
  for (int d = 0; d < 2; ++d) {
    Eigen::Vector2d xp = x, xm = x;
    xp(d) += h;
    xm(d) -= h;
    const Eigen::VectorXd fd =
        (k.CrossWithJacobian(X, xp, nullptr) - k.CrossWithJacobian(X, xm, nullptr)) / (2 * h);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(J(i, d), fd(i), 1e-7) << "point " << i << " dim " << d;
  }
  // At a training point the kernel is smooth (zero derivative), not singular.
  k.CrossWithJacobian(X, X.col(1), &J);
  EXPECT_EQ(J.row(1).norm(), 0.0);
}

TEST(Matern52KernelTest, PackAndUnpackRoundTripInLogSpace) {
  const GpHyperparameters hp = Hp({0.2, 3.0}, 0.5, 1e-4);
  const Eigen::VectorXd p = hp.Pack();
  ASSERT_EQ(p.size(), 4);
  EXPECT_NEAR(p(0), std::log(0.2), 1e-15);
  const GpHyperparameters back = GpHyperparameters::Unpack(p);
  EXPECT_NEAR(back.length_scales(1), 3.0, 1e-14);
  EXPECT_NEAR(back.signal_variance, 0.5, 1e-15);
  EXPECT_NEAR(back.noise_variance, 1e-4, 1e-18);
}

}  // namespace
}  // namespace btrl::bo
