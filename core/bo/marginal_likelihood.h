// NegativeLogMarginalLikelihood: -log p(y | X, theta) of a zero-mean Gaussian process with the
// Matérn 5/2 ARD kernel plus Gaussian noise, and its gradient with respect to the log-space
// hyper-parameters theta = GpHyperparameters::Pack(); the objective GaussianProcess::Fit minimises.
//
//   -log p = 0.5 y^T K^-1 y + 0.5 log det K + 0.5 n log(2 pi),   K = K_matern + noise I
//   d(-log p)/d theta_j = -0.5 tr((alpha alpha^T - K^-1) dK/d theta_j),   alpha = K^-1 y
//
// plus, optionally, a length-scale prior (below).
//
// The squared coordinate differences of all pairs are computed once at construction; each evaluation
// is a few element-wise passes, one Cholesky and one inverse (O(n^3)). When the covariance is not
// numerically positive definite (duplicate points with almost no noise) a jitter is added to its
// diagonal as in GaussianProcess (1e-10 s2, growing tenfold, at most 1e-2 s2) and the evaluation is
// counted in jittered_evaluations(); beyond that the value is +inf (the optimiser shortens its step).
//
// Thread safety: not thread-safe (counts evaluations); one per fit.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/bo/matern52_kernel.h"

namespace btrl::bo {

// An optional Gamma(shape, rate) prior on every length scale l (density ~ l^(shape-1) exp(-rate l)),
// turning the fit into maximum a posteriori: -log prior = -(shape - 1) log l + rate l is added per
// dimension (the prior is on l itself, as in GPyTorch, without a log-space Jacobian).
// shape = 0 means no prior (pure maximum likelihood).
struct LengthScalePrior {
  double shape = 0.0;
  double rate = 0.0;
};

class NegativeLogMarginalLikelihood {
 public:
  // X: dim x n points, y: n outputs (standardised by the caller). Both are copied.
  NegativeLogMarginalLikelihood(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                LengthScalePrior prior = {});

  // Value at log-space hyper-parameters (size dim + 2); the gradient when `grad` is not null.
  double operator()(const Eigen::VectorXd& log_params, Eigen::VectorXd* grad);

  int evaluations() const { return evaluations_; }
  int jittered_evaluations() const { return jittered_evaluations_; }

 private:
  Eigen::VectorXd y_;
  LengthScalePrior prior_;
  std::vector<Eigen::ArrayXXd> sq_diff_;  // per dimension: (x_id - x_jd)^2
  int evaluations_ = 0;
  int jittered_evaluations_ = 0;
};

}  // namespace btrl::bo
