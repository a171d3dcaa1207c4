// JitteredCholesky: the Cholesky factorisation of a GP training covariance with a diagonal jitter
// added only when it is needed, shared by the model (GaussianProcess) and its marginal-likelihood fit
// so both treat near-singular covariances (duplicate points with almost no noise) the same way.
//
// Policy: factorise K as given; if Eigen's LLT fails or a pivot (squared diagonal of L) is below
// 1e-12 * scale, retry with K + jitter I for jitter = 1e-10 * scale, growing tenfold up to
// 1e-2 * scale, where `scale` is the prior (signal) variance. The jitter used is returned so the
// caller can report it.
//
// Thread safety: a free function.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

namespace btrl::bo {

struct JitteredCholeskyResult {
  bool ok = false;       // false: not positive definite even with the largest jitter
  double jitter = 0.0;   // added to the diagonal (0 when the plain factorisation succeeded)
  int attempts = 0;      // factorisations tried
};

JitteredCholeskyResult JitteredCholesky(const Eigen::MatrixXd& K, double scale,
                                        Eigen::LLT<Eigen::MatrixXd>* llt);

// The smallest acceptable pivot for a covariance whose prior variance is `scale`; an incremental
// (rank-append) update whose new pivot falls below it must refactorise instead.
double MinCholeskyPivot(double scale);

}  // namespace btrl::bo
