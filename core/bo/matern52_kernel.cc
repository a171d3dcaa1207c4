#include "core/bo/matern52_kernel.h"

#include <cmath>

#include "core/common/logging.h"

namespace btrl::bo {
namespace {

constexpr double kSqrt5 = 2.23606797749978969640917366873127623544;

}  // namespace

Eigen::VectorXd GpHyperparameters::Pack() const {
  const int d = dim();
  Eigen::VectorXd p(d + 2);
  p.head(d) = length_scales.array().log();
  p(d) = std::log(signal_variance);
  p(d + 1) = std::log(noise_variance);
  return p;
}

GpHyperparameters GpHyperparameters::Unpack(const Eigen::VectorXd& log_params) {
  BTRL_CHECK(log_params.size() >= 3) << "need at least one length scale, s2 and noise";
  const int d = static_cast<int>(log_params.size()) - 2;
  GpHyperparameters hp;
  hp.length_scales = log_params.head(d).array().exp();
  hp.signal_variance = std::exp(log_params(d));
  hp.noise_variance = std::exp(log_params(d + 1));
  return hp;
}

Matern52Kernel::Matern52Kernel(const GpHyperparameters& hp) : hp_(hp) {
  BTRL_CHECK(hp.dim() >= 1) << "a kernel needs at least one length scale";
  BTRL_CHECK((hp.length_scales.array() > 0).all()) << "length scales must be positive";
  BTRL_CHECK(hp.signal_variance > 0) << "signal variance must be positive";
  inv_length_ = hp.length_scales.cwiseInverse();
}

double Matern52Kernel::OfDistance(double r) const {
  const double a = kSqrt5 * r;
  return hp_.signal_variance * (1.0 + a + a * a / 3.0) * std::exp(-a);
}

double Matern52Kernel::DerivativeFactor(double r) const {
  const double a = kSqrt5 * r;
  return hp_.signal_variance * (5.0 / 3.0) * (1.0 + a) * std::exp(-a);
}

double Matern52Kernel::operator()(const Eigen::Ref<const Eigen::VectorXd>& a,
                                  const Eigen::Ref<const Eigen::VectorXd>& b) const {
  const double r2 = ((a - b).cwiseProduct(inv_length_)).squaredNorm();
  return OfDistance(std::sqrt(r2));
}

Eigen::MatrixXd Matern52Kernel::Gram(const Eigen::MatrixXd& X) const {
  const Eigen::MatrixXd S = inv_length_.asDiagonal() * X;  // scaled points
  const Eigen::Index n = X.cols();
  Eigen::MatrixXd K(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    K(j, j) = hp_.signal_variance;
    for (Eigen::Index i = j + 1; i < n; ++i) {
      const double v = OfDistance((S.col(i) - S.col(j)).norm());
      K(i, j) = v;
      K(j, i) = v;
    }
  }
  return K;
}

Eigen::MatrixXd Matern52Kernel::Cross(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Q) const {
  BTRL_CHECK(X.rows() == dim() && Q.rows() == dim()) << "dimension mismatch";
  const Eigen::MatrixXd SX = inv_length_.asDiagonal() * X;
  const Eigen::MatrixXd SQ = inv_length_.asDiagonal() * Q;
  Eigen::MatrixXd C(X.cols(), Q.cols());
  for (Eigen::Index j = 0; j < Q.cols(); ++j) {
    for (Eigen::Index i = 0; i < X.cols(); ++i) C(i, j) = OfDistance((SX.col(i) - SQ.col(j)).norm());
  }
  return C;
}

Eigen::VectorXd Matern52Kernel::CrossWithJacobian(const Eigen::MatrixXd& X,
                                                  const Eigen::Ref<const Eigen::VectorXd>& x,
                                                  Eigen::MatrixXd* jacobian) const {
  BTRL_CHECK(X.rows() == dim() && x.size() == dim()) << "dimension mismatch";
  const Eigen::Index n = X.cols();
  Eigen::VectorXd k(n);
  if (jacobian) jacobian->resize(n, dim());
  const Eigen::VectorXd inv_l2 = inv_length_.cwiseAbs2();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::VectorXd diff = x - X.col(i);
    const double r = std::sqrt(diff.cwiseProduct(inv_length_).squaredNorm());
    k(i) = OfDistance(r);
    if (jacobian) {
      // dk/dx_d = dk/dr * dr/dx_d = -r F(r) * diff_d / (l_d^2 r) = -F(r) diff_d / l_d^2 (smooth at r=0)
      jacobian->row(i) = (-DerivativeFactor(r)) * diff.cwiseProduct(inv_l2).transpose();
    }
  }
  return k;
}

}  // namespace btrl::bo
