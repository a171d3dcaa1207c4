#include "core/bo/marginal_likelihood.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

#include "core/bo/jittered_cholesky.h"
#include "core/common/logging.h"

namespace btrl::bo {
namespace {

constexpr double kSqrt5 = 2.23606797749978969640917366873127623544;
constexpr double kLog2Pi = 1.83787706640934548356065947281123527972;

}  // namespace

NegativeLogMarginalLikelihood::NegativeLogMarginalLikelihood(const Eigen::MatrixXd& X,
                                                             const Eigen::VectorXd& y,
                                                             LengthScalePrior prior)
    : y_(y), prior_(prior) {
  BTRL_CHECK(X.cols() == y.size()) << X.cols() << " points, " << y.size() << " outputs";
  const Eigen::Index n = X.cols();
  sq_diff_.resize(X.rows());
  for (Eigen::Index d = 0; d < X.rows(); ++d) {
    Eigen::ArrayXXd& D = sq_diff_[d];
    D.resize(n, n);
    for (Eigen::Index j = 0; j < n; ++j) D.col(j) = (X.row(d).transpose().array() - X(d, j)).square();
  }
}

double NegativeLogMarginalLikelihood::operator()(const Eigen::VectorXd& log_params,
                                                 Eigen::VectorXd* grad) {
  ++evaluations_;
  const GpHyperparameters hp = GpHyperparameters::Unpack(log_params);
  const Eigen::Index n = y_.size();
  const int dim = hp.dim();
  BTRL_CHECK(dim == static_cast<int>(sq_diff_.size())) << "hyper-parameters for " << dim << " dims";
  Eigen::ArrayXXd r2 = sq_diff_[0] / (hp.length_scales(0) * hp.length_scales(0));
  for (int d = 1; d < dim; ++d) r2 += sq_diff_[d] / (hp.length_scales(d) * hp.length_scales(d));
  const Eigen::ArrayXXd a = kSqrt5 * r2.sqrt();
  const Eigen::ArrayXXd e = (-a).exp();
  Eigen::MatrixXd K = (hp.signal_variance * (1.0 + a + a.square() / 3.0) * e).matrix();
  K.diagonal().array() += hp.noise_variance;
  Eigen::LLT<Eigen::MatrixXd> llt;
  const JitteredCholeskyResult chol = JitteredCholesky(K, hp.signal_variance, &llt);
  if (!chol.ok) return std::numeric_limits<double>::infinity();
  if (chol.jitter > 0) ++jittered_evaluations_;
  const Eigen::VectorXd diag = llt.matrixLLT().diagonal();
  const Eigen::VectorXd alpha = llt.solve(y_);
  double value = 0.5 * y_.dot(alpha) + diag.array().log().sum() + 0.5 * static_cast<double>(n) * kLog2Pi;
  if (prior_.shape > 0) {
    for (int d = 0; d < dim; ++d) {
      value += -(prior_.shape - 1) * log_params(d) + prior_.rate * hp.length_scales(d);
    }
  }
  if (!grad) return value;

  Eigen::MatrixXd W = Eigen::MatrixXd::Identity(n, n);
  llt.solveInPlace(W);  // K^-1
  W = alpha * alpha.transpose() - W;
  const Eigen::ArrayXXd& Wa = W.array();
  grad->resize(dim + 2);
  // dk/d log l_d = F(r) (x_d - x'_d)^2 / l_d^2 with F = (5/3) s2 (1 + sqrt5 r) exp(-sqrt5 r).
  const Eigen::ArrayXXd WF = Wa * ((hp.signal_variance * (5.0 / 3.0)) * (1.0 + a) * e);
  for (int d = 0; d < dim; ++d) {
    (*grad)(d) = -0.5 * (WF * sq_diff_[d]).sum() / (hp.length_scales(d) * hp.length_scales(d));
  }
  // dK/d log s2 = K without the noise; dK/d log noise = noise I.
  const double tr_w = W.trace();
  (*grad)(dim) = -0.5 * ((Wa * K.array()).sum() - hp.noise_variance * tr_w);
  (*grad)(dim + 1) = -0.5 * hp.noise_variance * tr_w;
  if (prior_.shape > 0) {
    for (int d = 0; d < dim; ++d) (*grad)(d) += -(prior_.shape - 1) + prior_.rate * hp.length_scales(d);
  }
  return value;
}

}  // namespace btrl::bo
