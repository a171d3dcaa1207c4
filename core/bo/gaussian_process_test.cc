#include "core/bo/gaussian_process.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

namespace btrl::bo {
namespace {

constexpr double kSqrt5 = 2.23606797749978969640917366873127623544;

GpHyperparameters Hp1(double l, double s2, double noise) {
  GpHyperparameters hp;
  hp.length_scales = Eigen::VectorXd::Constant(1, l);
  hp.signal_variance = s2;
  hp.noise_variance = noise;
  return hp;
}

// Matérn 5/2 in 1-D written out by hand, independently of Matern52Kernel.
double K1(double a, double b, double l, double s2) {
  const double r = std::abs(a - b) / l;
  return s2 * (1 + kSqrt5 * r + 5.0 / 3.0 * r * r) * std::exp(-kSqrt5 * r);
}

// Two observations y = (1, 3) at x = (0.2, 0.7), fixed hyper-parameters. Standardised outputs are
// (-1, 1) (mean 2, population sd 1). With a = s2 + noise, b = k(0.2, 0.7), c_i = k(x_i, x):
//   K^-1 = [[a, -b], [-b, a]] / (a^2 - b^2)
//   mean(x) = 2 + (c2 - c1) (a + b) / (a^2 - b^2) = 2 + (c2 - c1) / (a - b)
//   var(x)  = s2 - (a (c1^2 + c2^2) - 2 b c1 c2) / (a^2 - b^2)
TEST(GaussianProcessTest, TwoPointPosteriorMatchesTheClosedForm) {
  const double l = 0.4, s2 = 1.5, noise = 0.01;
  GaussianProcess gp(1);
  Eigen::MatrixXd X(1, 2);
  X << 0.2, 0.7;
  ASSERT_TRUE(gp.SetData(X, Eigen::Vector2d(1.0, 3.0), Hp1(l, s2, noise)).ok());
  EXPECT_DOUBLE_EQ(gp.output_mean(), 2.0);
  EXPECT_DOUBLE_EQ(gp.output_scale(), 1.0);

  const double a = s2 + noise, b = K1(0.2, 0.7, l, s2);
  for (double x : {0.0, 0.2, 0.45, 0.6, 1.0}) {
    const double c1 = K1(0.2, x, l, s2), c2 = K1(0.7, x, l, s2);
    const double mean = 2.0 + (c2 - c1) / (a - b);
    const double var = s2 - (a * (c1 * c1 + c2 * c2) - 2 * b * c1 * c2) / (a * a - b * b);
    const GpPosterior p = gp.Predict(Eigen::VectorXd::Constant(1, x));
    EXPECT_NEAR(p.mean, mean, 1e-12) << "x = " << x;
    EXPECT_NEAR(p.variance, var, 1e-12) << "x = " << x;
  }
  // log p(y) = -0.5 y^T K^-1 y - 0.5 log det K - log(2 pi), y = (-1, 1): y^T K^-1 y = 2 / (a - b).
  const double lml = -1.0 / (a - b) - 0.5 * std::log(a * a - b * b) - std::log(2 * M_PI);
  EXPECT_NEAR(gp.LogMarginalLikelihood(), lml, 1e-12);
}

TEST(GaussianProcessTest, OutputsAreReportedInTheCallersUnits) {
  // Scaling y by 100 scales the posterior mean by 100 and the variance by 10^4.
  Eigen::MatrixXd X(1, 3);
  X << 0.1, 0.5, 0.8;
  const Eigen::Vector3d y(0.3, -1.0, 2.0);
  GaussianProcess a(1), b(1);
  ASSERT_TRUE(a.SetData(X, y, Hp1(0.3, 1.0, 1e-4)).ok());
  ASSERT_TRUE(b.SetData(X, 100 * y, Hp1(0.3, 1.0, 1e-4)).ok());
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.33);
  EXPECT_NEAR(b.Predict(q).mean, 100 * a.Predict(q).mean, 1e-10);
  EXPECT_NEAR(b.Predict(q).variance, 1e4 * a.Predict(q).variance, 1e-8);
}

TEST(GaussianProcessTest, BatchAndGradientPredictionsAgree) {
  Eigen::MatrixXd X = (Eigen::MatrixXd::Random(2, 8).array() + 1) / 2;
  Eigen::VectorXd y = Eigen::VectorXd::Random(8);
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector2d(0.3, 0.6);
  hp.signal_variance = 0.8;
  hp.noise_variance = 1e-4;
  GaussianProcess gp(2);
  ASSERT_TRUE(gp.SetData(X, y, hp).ok());
  const Eigen::MatrixXd Q = (Eigen::MatrixXd::Random(2, 5).array() + 1) / 2;
  Eigen::VectorXd mean, var;
  gp.PredictBatch(Q, &mean, &var);
  for (int j = 0; j < 5; ++j) {
    Eigen::VectorXd dm, dv;
    const GpPosterior p = gp.PredictWithGradient(Q.col(j), &dm, &dv);
    EXPECT_NEAR(p.mean, mean(j), 1e-12);
    EXPECT_NEAR(p.variance, var(j), 1e-12);
    const double h = 1e-6;
    for (int d = 0; d < 2; ++d) {
      Eigen::VectorXd qp = Q.col(j), qm = Q.col(j);
      qp(d) += h;
      qm(d) -= h;
      EXPECT_NEAR(dm(d), (gp.Predict(qp).mean - gp.Predict(qm).mean) / (2 * h), 1e-6);
      EXPECT_NEAR(dv(d), (gp.Predict(qp).variance - gp.Predict(qm).variance) / (2 * h), 1e-6);
    }
  }
}

TEST(GaussianProcessTest, AppendMatchesADenseSolveWithTheSameStandardisation) {
  Eigen::MatrixXd X = (Eigen::MatrixXd::Random(3, 7).array() + 1) / 2;
  Eigen::VectorXd y = Eigen::VectorXd::Random(7);
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector3d(0.4, 0.5, 0.9);
  hp.signal_variance = 1.2;
  hp.noise_variance = 1e-3;
  GaussianProcess gp(3);
  ASSERT_TRUE(gp.SetData(X.leftCols(4), y.head(4), hp).ok());
  for (int i = 4; i < 7; ++i) ASSERT_TRUE(gp.Append(X.col(i), y(i)).ok());
  EXPECT_EQ(gp.size(), 7);
  EXPECT_EQ(gp.stats().appends, 3);
  EXPECT_EQ(gp.stats().factorisations, 1);

  const double m = gp.output_mean(), s = gp.output_scale();
  const Matern52Kernel k(hp);
  Eigen::MatrixXd K = k.Gram(X);
  K.diagonal().array() += hp.noise_variance;
  const Eigen::VectorXd ys = (y.array() - m) / s;
  const Eigen::Vector3d q(0.3, 0.6, 0.2);
  const Eigen::VectorXd c = k.CrossWithJacobian(X, q, nullptr);
  const Eigen::VectorXd Kc = K.ldlt().solve(c);
  const GpPosterior p = gp.Predict(q);
  EXPECT_NEAR(p.mean, m + s * c.dot(K.ldlt().solve(ys)), 1e-10);
  EXPECT_NEAR(p.variance, s * s * (hp.signal_variance - c.dot(Kc)), 1e-10);
  const double lml = -0.5 * ys.dot(K.ldlt().solve(ys)) - 0.5 * std::log(K.determinant()) -
                     0.5 * 7 * std::log(2 * M_PI);
  EXPECT_NEAR(gp.LogMarginalLikelihood(), lml, 1e-9);
}

TEST(GaussianProcessTest, FitFindsALocalMaximumOfTheMarginalLikelihood) {
  const int n = 15;
  Eigen::MatrixXd X(1, n);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    X(0, i) = (i + 0.5) / n;
    y(i) = std::sin(6 * X(0, i)) + 0.5 * X(0, i);
  }
  GaussianProcess gp(1);
  Rng rng(5);
  GpFitOptions o;
  o.length_scale_prior = {};  // pure maximum likelihood, so LogMarginalLikelihood() is the objective
  ASSERT_TRUE(gp.Fit(X, y, o, rng).ok());
  EXPECT_EQ(gp.stats().fits, 1);
  const double best = gp.LogMarginalLikelihood();
  const GpHyperparameters fitted = gp.hyperparameters();
  const Eigen::VectorXd p = fitted.Pack();
  // Every single-coordinate move in log-space (that stays inside the bounds) lowers the likelihood.
  const Eigen::Vector3d lo(std::log(o.min_length_scale), std::log(o.min_signal_variance),
                           std::log(o.min_noise_variance));
  const Eigen::Vector3d hi(std::log(o.max_length_scale), std::log(o.max_signal_variance),
                           std::log(o.max_noise_variance));
  for (int i = 0; i < 3; ++i) {
    for (double step : {-0.05, 0.05}) {
      Eigen::VectorXd q = p;
      q(i) += step;
      if (q(i) < lo(i) || q(i) > hi(i)) continue;
      GaussianProcess other(1);
      ASSERT_TRUE(other.SetData(X, y, GpHyperparameters::Unpack(q)).ok());
      EXPECT_LT(other.LogMarginalLikelihood(), best + 1e-9)
          << "coordinate " << i << " step " << step << " at " << p.transpose();
    }
  }
  // A smooth noiseless function: the fit interpolates closely.
  EXPECT_NEAR(gp.Predict(X.col(3)).mean, y(3), 1e-2);
}

TEST(GaussianProcessTest, FitGivesAnIrrelevantInputALongLengthScale) {
  const int n = 30;
  Rng rng(9);
  Eigen::MatrixXd X(2, n);
  Eigen::VectorXd y(n);
  for (int i = 0; i < n; ++i) {
    X(0, i) = rng.Uniform01();
    X(1, i) = rng.Uniform01();
    y(i) = std::cos(5 * X(0, i));  // ignores x1
  }
  GaussianProcess gp(2);
  ASSERT_TRUE(gp.Fit(X, y, GpFitOptions{}, rng).ok());
  EXPECT_GT(gp.hyperparameters().length_scales(1), 5 * gp.hyperparameters().length_scales(0));
}

TEST(GaussianProcessTest, DuplicatePointsWithoutNoiseAreFactorisedWithAReportedJitter) {
  Eigen::MatrixXd X(1, 3);
  X << 0.3, 0.3, 0.8;
  GaussianProcess gp(1);
  ASSERT_TRUE(gp.SetData(X, Eigen::Vector3d(1.0, 1.0, 2.0), Hp1(0.5, 1.0, 0.0)).ok());
  EXPECT_GT(gp.jitter(), 0.0);
  EXPECT_EQ(gp.stats().jitter_events, 1);
  EXPECT_EQ(gp.stats().max_jitter, gp.jitter());
  EXPECT_TRUE(std::isfinite(gp.Predict(Eigen::VectorXd::Constant(1, 0.5)).mean));

  // Distinct points need none.
  GaussianProcess clean(1);
  X << 0.1, 0.3, 0.8;
  ASSERT_TRUE(clean.SetData(X, Eigen::Vector3d(1.0, 1.0, 2.0), Hp1(0.5, 1.0, 1e-6)).ok());
  EXPECT_EQ(clean.jitter(), 0.0);
  EXPECT_EQ(clean.stats().jitter_events, 0);
}

TEST(GaussianProcessTest, AppendingADuplicateWithoutNoiseRefactorisesWithJitter) {
  Eigen::MatrixXd X(1, 2);
  X << 0.2, 0.6;
  GaussianProcess gp(1);
  ASSERT_TRUE(gp.SetData(X, Eigen::Vector2d(0.0, 1.0), Hp1(0.3, 1.0, 0.0)).ok());
  EXPECT_EQ(gp.stats().jitter_events, 0);
  ASSERT_TRUE(gp.Append(Eigen::VectorXd::Constant(1, 0.6), 1.0).ok());
  EXPECT_EQ(gp.size(), 3);
  EXPECT_EQ(gp.stats().append_refactorisations, 1);
  EXPECT_EQ(gp.stats().jitter_events, 1);
  EXPECT_GT(gp.jitter(), 0.0);
}

TEST(GaussianProcessTest, DuplicatePointsFitWithoutJitterThanksToTheNoiseFloor) {
  Eigen::MatrixXd X(2, 12);
  Eigen::VectorXd y(12);
  for (int i = 0; i < 12; ++i) {
    X(0, i) = (i % 3) * 0.4;  // every point four times
    X(1, i) = 0.5;
    y(i) = X(0, i) * X(0, i);
  }
  GaussianProcess gp(2);
  Rng rng(2);
  ASSERT_TRUE(gp.Fit(X, y, GpFitOptions{}, rng).ok());
  EXPECT_EQ(gp.stats().jitter_events, 0);
  EXPECT_NEAR(gp.Predict(X.col(1)).mean, y(1), 1e-2);
}

TEST(GaussianProcessTest, RejectsBadInputAndKeepsItsState) {
  GaussianProcess gp(2);
  Eigen::MatrixXd X = Eigen::MatrixXd::Constant(2, 2, 0.5);
  X(0, 1) = 0.1;
  GpHyperparameters hp;
  hp.length_scales = Eigen::Vector2d(0.3, 0.3);
  ASSERT_TRUE(gp.SetData(X, Eigen::Vector2d(0, 1), hp).ok());

  Status s = gp.SetData(X, Eigen::Vector2d(0, std::nan("")), hp);
  EXPECT_EQ(s.code(), StatusCode::kInvalidArgument);
  EXPECT_NE(s.message().find("output 1"), std::string::npos) << s;
  EXPECT_EQ(gp.SetData(Eigen::MatrixXd::Zero(3, 2), Eigen::Vector2d(0, 1), hp).code(),
            StatusCode::kInvalidArgument);
  EXPECT_EQ(gp.SetData(X, Eigen::Vector3d(0, 1, 2), hp).code(), StatusCode::kInvalidArgument);
  GpHyperparameters bad = hp;
  bad.length_scales(1) = -1;
  EXPECT_EQ(gp.SetData(X, Eigen::Vector2d(0, 1), bad).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(gp.Append(Eigen::Vector2d(0.2, 0.2), INFINITY).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(gp.Append(Eigen::Vector3d(0.2, 0.2, 0.2), 1.0).code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(gp.size(), 2);

  GaussianProcess empty(1);
  EXPECT_EQ(empty.Append(Eigen::VectorXd::Zero(1), 0.0).code(), StatusCode::kFailedPrecondition);
}

}  // namespace
}  // namespace btrl::bo
