#include "core/bo/gaussian_process.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/bo/jittered_cholesky.h"
#include "core/bo/marginal_likelihood.h"
#include "core/common/logging.h"

namespace btrl::bo {
namespace {

constexpr double kLog2Pi = 1.83787706640934548356065947281123527972;

// Standardisation: population mean and standard deviation; scale 1 for constant outputs.
void Standardise(const Eigen::VectorXd& y, double* mean, double* scale) {
  *mean = y.mean();
  const double var = (y.array() - *mean).square().mean();
  *scale = var > 0 ? std::sqrt(var) : 1.0;
  if (!(*scale > 1e-300) || !std::isfinite(*scale)) *scale = 1.0;
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

}  // namespace

Status ValidateGpFitOptions(const GpFitOptions& o) {
  const auto range = [](const char* name, double lo, double hi) -> Status {
    if (!(lo > 0 && lo <= hi && std::isfinite(hi))) {
      return InvalidArgumentError(std::string("GpFitOptions: ") + name + " bounds [" + Num(lo) + ", " +
                                  Num(hi) + "] must be positive and finite with min <= max");
    }
    return Status::Ok();
  };
  BTRL_RETURN_IF_ERROR(range("length scale", o.min_length_scale, o.max_length_scale));
  BTRL_RETURN_IF_ERROR(range("signal variance", o.min_signal_variance, o.max_signal_variance));
  BTRL_RETURN_IF_ERROR(range("noise variance", o.min_noise_variance, o.max_noise_variance));
  if (o.random_restarts < 0 || o.local_starts < 1) {
    return InvalidArgumentError("GpFitOptions: random_restarts must be >= 0 and local_starts >= 1");
  }
  if (!(o.length_scale_prior.shape >= 0 && o.length_scale_prior.rate >= 0) ||
      !std::isfinite(o.length_scale_prior.shape) || !std::isfinite(o.length_scale_prior.rate)) {
    return InvalidArgumentError("GpFitOptions: length_scale_prior shape and rate must be finite and >= 0");
  }
  return Status::Ok();
}

GaussianProcess::GaussianProcess(int dim) : dim_(dim) {
  BTRL_CHECK(dim >= 1) << "GaussianProcess needs dim >= 1, got " << dim;
  X_.resize(dim, 0);
  hp_.length_scales = Eigen::VectorXd::Constant(dim, 0.3);
}

Status GaussianProcess::ValidateData(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) const {
  if (X.rows() != dim_) {
    return InvalidArgumentError("inputs have " + std::to_string(X.rows()) + " rows, expected dim " +
                                std::to_string(dim_));
  }
  if (X.cols() < 1) return InvalidArgumentError("a Gaussian process needs at least one point");
  if (X.cols() != y.size()) {
    return InvalidArgumentError(std::to_string(X.cols()) + " inputs but " + std::to_string(y.size()) +
                                " outputs");
  }
  for (Eigen::Index i = 0; i < X.cols(); ++i) {
    if (!X.col(i).allFinite()) return InvalidArgumentError("input " + std::to_string(i) + " is not finite");
    if (!std::isfinite(y(i))) return InvalidArgumentError("output " + std::to_string(i) + " is not finite");
  }
  return Status::Ok();
}

Status GaussianProcess::ValidateHyperparameters(const GpHyperparameters& hp) const {
  if (hp.dim() != dim_) {
    return InvalidArgumentError("hyper-parameters have " + std::to_string(hp.dim()) +
                                " length scales, expected " + std::to_string(dim_));
  }
  for (int d = 0; d < dim_; ++d) {
    if (!(hp.length_scales(d) > 0) || !std::isfinite(hp.length_scales(d))) {
      return InvalidArgumentError("length scale " + std::to_string(d) + " = " +
                                  Num(hp.length_scales(d)) + " must be positive and finite");
    }
  }
  if (!(hp.signal_variance > 0) || !std::isfinite(hp.signal_variance)) {
    return InvalidArgumentError("signal variance " + Num(hp.signal_variance) + " must be positive");
  }
  if (!(hp.noise_variance >= 0) || !std::isfinite(hp.noise_variance)) {
    return InvalidArgumentError("noise variance " + Num(hp.noise_variance) + " must be >= 0");
  }
  return Status::Ok();
}

Status GaussianProcess::Factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y_std,
                                  const GpHyperparameters& hp) {
  const Matern52Kernel kernel(hp);
  Eigen::MatrixXd K = kernel.Gram(X);
  K.diagonal().array() += hp.noise_variance;
  Eigen::LLT<Eigen::MatrixXd> llt;
  const JitteredCholeskyResult chol = JitteredCholesky(K, hp.signal_variance, &llt);
  stats_.factorisations += chol.attempts;
  if (!chol.ok) {
    return FailedPreconditionError(
        "the training covariance is not positive definite even with the largest jitter");
  }
  const Eigen::Index n = X.cols();
  X_ = X;
  n_ = static_cast<int>(n);
  hp_ = hp;
  jitter_ = chol.jitter;
  L_.resize(std::max<Eigen::Index>(n, 16), std::max<Eigen::Index>(n, 16));
  L_.topLeftCorner(n, n) = llt.matrixL();
  alpha_ = llt.solve(y_std);
  if (chol.jitter > 0) {
    ++stats_.jitter_events;
    stats_.max_jitter = std::max(stats_.max_jitter, chol.jitter);
  }
  return Status::Ok();
}

Status GaussianProcess::SetData(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                const GpHyperparameters& hp) {
  BTRL_RETURN_IF_ERROR(ValidateData(X, y));
  BTRL_RETURN_IF_ERROR(ValidateHyperparameters(hp));
  double mean, scale;
  Standardise(y, &mean, &scale);
  const Eigen::VectorXd y_std = (y.array() - mean) / scale;
  BTRL_RETURN_IF_ERROR(Factorise(X, y_std, hp));
  y_ = y;
  y_std_ = y_std;
  y_mean_ = mean;
  y_scale_ = scale;
  return Status::Ok();
}

Status GaussianProcess::Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                            const GpFitOptions& options, Rng& rng, const GpHyperparameters* warm_start) {
  BTRL_RETURN_IF_ERROR(ValidateData(X, y));
  BTRL_RETURN_IF_ERROR(ValidateGpFitOptions(options));
  if (warm_start) BTRL_RETURN_IF_ERROR(ValidateHyperparameters(*warm_start));

  double mean, scale;
  Standardise(y, &mean, &scale);
  const Eigen::VectorXd y_std = (y.array() - mean) / scale;

  const int p = dim_ + 2;
  Eigen::VectorXd lo(p), hi(p);
  lo.head(dim_).setConstant(std::log(options.min_length_scale));
  hi.head(dim_).setConstant(std::log(options.max_length_scale));
  lo(dim_) = std::log(options.min_signal_variance);
  hi(dim_) = std::log(options.max_signal_variance);
  lo(dim_ + 1) = std::log(options.min_noise_variance);
  hi(dim_ + 1) = std::log(options.max_noise_variance);

  std::vector<Eigen::VectorXd> starts;
  if (warm_start) starts.push_back(warm_start->Pack().cwiseMax(lo).cwiseMin(hi));
  {
    GpHyperparameters def;
    def.length_scales = Eigen::VectorXd::Constant(dim_, 0.3);
    def.signal_variance = 1.0;
    def.noise_variance = 1e-3;
    starts.push_back(def.Pack().cwiseMax(lo).cwiseMin(hi));
  }
  for (int r = 0; r < options.random_restarts; ++r) {
    Eigen::VectorXd s(p);
    for (int i = 0; i < p; ++i) s(i) = rng.Uniform(lo(i), hi(i));
    starts.push_back(s);
  }

  NegativeLogMarginalLikelihood nll(X, y_std, options.length_scale_prior);
  const BoxObjective objective = [&nll](const Eigen::VectorXd& x, Eigen::VectorXd* g) {
    return nll(x, g);
  };
  std::vector<double> screen(starts.size());
  for (size_t i = 0; i < starts.size(); ++i) {
    screen[i] = nll(starts[i], nullptr);
    if (!std::isfinite(screen[i])) screen[i] = std::numeric_limits<double>::infinity();
  }
  std::vector<int> order(starts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&screen](int a, int b) { return screen[a] < screen[b]; });
  const size_t refined = std::min(order.size(), static_cast<size_t>(std::max(1, options.local_starts)));

  Eigen::VectorXd best;
  double best_value = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < refined; ++i) {
    const BoxMinimum m = MinimiseInBox(objective, starts[order[i]], lo, hi, options.minimiser);
    if (std::isfinite(m.value) && m.value < best_value) {  // first best wins ties: deterministic
      best_value = m.value;
      best = m.x;
    }
  }
  stats_.likelihood_evaluations += nll.evaluations();
  stats_.likelihood_jitter_events += nll.jittered_evaluations();
  if (best.size() == 0) {
    return FailedPreconditionError("the marginal likelihood is not finite at any start");
  }
  BTRL_RETURN_IF_ERROR(Factorise(X, y_std, GpHyperparameters::Unpack(best)));
  y_ = y;
  y_std_ = y_std;
  y_mean_ = mean;
  y_scale_ = scale;
  ++stats_.fits;
  return Status::Ok();
}

Status GaussianProcess::Append(const Eigen::VectorXd& x, double y) {
  if (n_ < 1) return FailedPreconditionError("Append() before SetData() or Fit()");
  if (x.size() != dim_) {
    return InvalidArgumentError("point has " + std::to_string(x.size()) + " values, expected " +
                                std::to_string(dim_));
  }
  if (!x.allFinite()) return InvalidArgumentError("point is not finite");
  if (!std::isfinite(y)) return InvalidArgumentError("output " + Num(y) + " is not finite");

  const double y_std = (y - y_mean_) / y_scale_;
  const Matern52Kernel kernel(hp_);
  const Eigen::VectorXd k = kernel.CrossWithJacobian(X_, x, nullptr);
  const Eigen::VectorXd l = Lower().solve(k);
  const double pivot = hp_.signal_variance + hp_.noise_variance + jitter_ - l.squaredNorm();

  Eigen::MatrixXd X_new(dim_, n_ + 1);
  X_new.leftCols(n_) = X_;
  X_new.col(n_) = x;
  Eigen::VectorXd y_new(n_ + 1), y_std_new(n_ + 1);
  y_new << y_, y;
  y_std_new << y_std_, y_std;

  if (!(pivot >= MinCholeskyPivot(hp_.signal_variance))) {
    // The new point (nearly) duplicates the span of the old ones: refactorise, with jitter if needed.
    ++stats_.append_refactorisations;
    BTRL_RETURN_IF_ERROR(Factorise(X_new, y_std_new, hp_));
  } else {
    if (L_.rows() < n_ + 1) {
      const Eigen::Index cap = std::max<Eigen::Index>(2 * L_.rows(), n_ + 1);
      Eigen::MatrixXd bigger(cap, cap);
      bigger.topLeftCorner(n_, n_) = L_.topLeftCorner(n_, n_);
      L_.swap(bigger);
    }
    L_.block(n_, 0, 1, n_) = l.transpose();
    L_(n_, n_) = std::sqrt(pivot);
    X_.swap(X_new);
    ++n_;
    alpha_ = Lower().transpose().solve(Lower().solve(y_std_new));
    ++stats_.appends;
  }
  y_.swap(y_new);
  y_std_.swap(y_std_new);
  return Status::Ok();
}

double GaussianProcess::LogMarginalLikelihood() const {
  BTRL_CHECK(n_ >= 1) << "LogMarginalLikelihood() without data";
  const double log_det = 2.0 * L_.topLeftCorner(n_, n_).diagonal().array().log().sum();
  return -0.5 * y_std_.dot(alpha_) - 0.5 * log_det - 0.5 * n_ * kLog2Pi;
}

GpPosterior GaussianProcess::Predict(const Eigen::VectorXd& x) const {
  return PredictWithGradient(x, nullptr, nullptr);
}

void GaussianProcess::PredictBatch(const Eigen::MatrixXd& Q, Eigen::VectorXd* mean,
                                   Eigen::VectorXd* variance) const {
  BTRL_CHECK(n_ >= 1) << "PredictBatch() without data";
  const Matern52Kernel kernel(hp_);
  Eigen::MatrixXd C = kernel.Cross(X_, Q);  // n x m
  *mean = (C.transpose() * alpha_).array() * y_scale_ + y_mean_;
  Lower().solveInPlace(C);
  *variance = ((hp_.signal_variance - C.colwise().squaredNorm().array()).max(0.0) *
               (y_scale_ * y_scale_)).matrix().transpose();
}

GpPosterior GaussianProcess::PredictWithGradient(const Eigen::VectorXd& x, Eigen::VectorXd* d_mean,
                                                 Eigen::VectorXd* d_variance) const {
  BTRL_CHECK(n_ >= 1) << "Predict() without data";
  BTRL_CHECK(x.size() == dim_) << "point of size " << x.size() << ", expected " << dim_;
  const Matern52Kernel kernel(hp_);
  const bool grad = d_mean || d_variance;
  Eigen::MatrixXd J;
  const Eigen::VectorXd k = kernel.CrossWithJacobian(X_, x, grad ? &J : nullptr);
  const Eigen::VectorXd v = Lower().solve(k);
  GpPosterior post;
  const double var_std = hp_.signal_variance - v.squaredNorm();
  post.mean = y_mean_ + y_scale_ * k.dot(alpha_);
  post.variance = std::max(var_std, 0.0) * y_scale_ * y_scale_;
  if (d_mean) *d_mean = (J.transpose() * alpha_) * y_scale_;
  if (d_variance) {
    if (var_std > 0) {
      // var = s2 - k^T K^-1 k (k(x, x) = s2 is constant), so d var / dx = -2 J^T K^-1 k.
      const Eigen::VectorXd w = Lower().transpose().solve(v);
      *d_variance = (-2.0 * y_scale_ * y_scale_) * (J.transpose() * w);
    } else {
      *d_variance = Eigen::VectorXd::Zero(dim_);
    }
  }
  return post;
}

}  // namespace btrl::bo
