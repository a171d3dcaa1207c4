// Matern52Kernel: the Matérn 5/2 covariance with automatic relevance determination (one length scale
// per input dimension), the Gaussian process prior of BT-BO (SPEC.md §3).
//
//   r^2     = sum_d ((x_d - x'_d) / l_d)^2
//   k(x,x') = s2 * (1 + sqrt(5) r + 5/3 r^2) * exp(-sqrt(5) r)
//
// with length scales l_d > 0 (in the units of the inputs; BT-BO feeds inputs normalised to the unit
// box), signal variance s2 > 0 (in squared output units). The observation noise variance lives in the
// same hyper-parameter struct because the marginal likelihood fits all of them together.
//
// Points are the columns of a dim x n matrix (Eigen is column-major, so a point is contiguous).
//
// Thread safety: immutable values; share freely.
#pragma once

#include <Eigen/Core>

namespace btrl::bo {

struct GpHyperparameters {
  Eigen::VectorXd length_scales;  // l_d > 0, one per input dimension
  double signal_variance = 1.0;   // s2 > 0
  double noise_variance = 1e-6;   // sigma_n^2 >= 0, added to the diagonal of the training Gram matrix

  int dim() const { return static_cast<int>(length_scales.size()); }

  // Log-space packing used by the marginal-likelihood optimiser:
  // [log l_1, ..., log l_dim, log s2, log sigma_n^2]. Unpack(Pack()) == *this up to rounding.
  Eigen::VectorXd Pack() const;
  static GpHyperparameters Unpack(const Eigen::VectorXd& log_params);
};

class Matern52Kernel {
 public:
  explicit Matern52Kernel(const GpHyperparameters& hp);

  const GpHyperparameters& hyperparameters() const { return hp_; }
  int dim() const { return hp_.dim(); }

  // k(a, b) for two points of dim() components.
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& a,
                    const Eigen::Ref<const Eigen::VectorXd>& b) const;

  // k as a function of the scaled distance r (r >= 0), and (5/3) s2 (1 + sqrt5 r) exp(-sqrt5 r),
  // the factor that appears in every derivative: dk/dr = -r * DerivativeFactor(r).
  double OfDistance(double r) const;
  double DerivativeFactor(double r) const;

  // The n x n Gram matrix K_ij = k(X_i, X_j) of the columns of X (no noise on the diagonal).
  Eigen::MatrixXd Gram(const Eigen::MatrixXd& X) const;

  // The n x m cross-covariance C_ij = k(X_i, Q_j).
  Eigen::MatrixXd Cross(const Eigen::MatrixXd& X, const Eigen::MatrixXd& Q) const;

  // k(X_i, x) for every column of X (size n), and, when `jacobian` is not null, its n x dim Jacobian
  // with respect to x: J_id = d k(X_i, x) / d x_d.
  Eigen::VectorXd CrossWithJacobian(const Eigen::MatrixXd& X,
                                    const Eigen::Ref<const Eigen::VectorXd>& x,
                                    Eigen::MatrixXd* jacobian) const;

 private:
  GpHyperparameters hp_;
  Eigen::VectorXd inv_length_;  // 1 / l_d
};

}  // namespace btrl::bo
