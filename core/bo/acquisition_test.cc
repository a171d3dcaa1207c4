#include "core/bo/acquisition.h"

#include <gtest/gtest.h>

#include <cmath>

namespace btrl::bo {
namespace {

GaussianProcess MakeGp() {
  Rng rng(4);
  Eigen::MatrixXd X(2, 12);
  Eigen::VectorXd y(12);
  for (int i = 0; i < 12; ++i) {
    X(0, i) = rng.Uniform01();
    X(1, i) = rng.Uniform01();
    y(i) = -((X(0, i) - 0.6) * (X(0, i) - 0.6) + 2 * (X(1, i) - 0.3) * (X(1, i) - 0.3));
  }
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector2d(0.4, 0.3);
  hp.signal_variance = 1.0;
  hp.noise_variance = 1e-6;
  GaussianProcess gp(2);
  BTRL_CHECK(gp.SetData(X, y, hp).ok());
  return gp;
}

TEST(AcquisitionTest, LogEiGradientMatchesFiniteDifferences) {
  const GaussianProcess gp = MakeGp();
  const double best = gp.outputs().maxCoeff();
  for (const Eigen::Vector2d& x : {Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(0.9, 0.1),
                                  Eigen::Vector2d(0.61, 0.33)}) {
    Eigen::VectorXd g;
    LogExpectedImprovementAt(gp, x, best, 0.0, &g);
    const double h = 1e-6;
    for (int d = 0; d < 2; ++d) {
      Eigen::VectorXd xp = x, xm = x;
      xp(d) += h;
      xm(d) -= h;
      const double fd = (LogExpectedImprovementAt(gp, xp, best, 0.0, nullptr) -
                         LogExpectedImprovementAt(gp, xm, best, 0.0, nullptr)) / (2 * h);
      EXPECT_NEAR(g(d), fd, 1e-4 * std::max(1.0, std::abs(fd))) << x.transpose() << " dim " << d;
    }
  }
}

TEST(AcquisitionTest, LocalSearchBeatsEveryScreenedCandidateAndStaysInTheBox) {
  const GaussianProcess gp = MakeGp();
  const double best = gp.outputs().maxCoeff();
  AcquisitionOptions o;
  Rng rng(8);
  const AcquisitionResult r = MaximiseExpectedImprovement(gp, best, o, rng);
  EXPECT_TRUE(((r.x.array() >= 0) && (r.x.array() <= 1)).all());
  EXPECT_NEAR(r.log_ei, LogExpectedImprovementAt(gp, r.x, best, 0.0, nullptr), 1e-12);
  Rng grid_rng(99);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector2d q(grid_rng.Uniform01(), grid_rng.Uniform01());
    ASSERT_LE(LogExpectedImprovementAt(gp, q, best, 0.0, nullptr), r.log_ei + 1e-9) << q.transpose();
  }
  EXPECT_GT(r.evaluations, o.random_candidates + o.local_candidates);
}

TEST(AcquisitionTest, TheSameStreamGivesTheSamePoint) {
  const GaussianProcess gp = MakeGp();
  Rng a(3), b(3);
  const double best = gp.outputs().maxCoeff();
  EXPECT_EQ(MaximiseExpectedImprovement(gp, best, {}, a).x, MaximiseExpectedImprovement(gp, best, {}, b).x);
}

}  // namespace
}  // namespace btrl::bo
