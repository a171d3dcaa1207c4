// GaussianProcess: Gaussian-process regression with a Matérn 5/2 ARD kernel, the surrogate model of
// BT-BO (SPEC.md §3).
//
// Contract:
// - Inputs are points in the unit box (BayesianOptimiser normalises the parameter bounds); they are
//   the columns of a dim x n matrix. Outputs are standardised internally (y_std = (y - mean) / scale,
//   population standard deviation; scale = 1 when all outputs are equal or n = 1); every prediction is
//   returned in the caller's output units. The standardisation is fixed when data are set or fitted
//   and stays fixed across Append(), so that the Cholesky factor can be extended incrementally.
// - Hyper-parameters (GpHyperparameters) are in unit-box input units and standardised output units.
//   Fit() chooses them by maximising the log marginal likelihood (plus, by default, a weak Gamma
//   prior on the length scales: GpFitOptions), multi-start, in log-space within GpFitOptions' bounds;
//   SetData() takes them as given.
// - The training covariance K + (noise + jitter) I is factorised with a Cholesky decomposition
//   (Eigen LLT). Append() extends the factor by one row in O(n^2). A jitter is added to the diagonal
//   only when the factorisation fails or a pivot is tiny (for example duplicate points with no noise);
//   every such event is counted in stats() and the jitter in use is visible through jitter().
// - Predict* return the posterior of the latent function (the noise variance is not included).
//
// Errors: bad input (size mismatch, non-finite values, hyper-parameters out of range) returns
// InvalidArgument and leaves the model unchanged. A factorisation that fails even with the largest
// jitter returns FailedPrecondition and leaves the model unchanged.
//
// Thread safety: const methods may run concurrently; mutation needs exclusive access.
#pragma once

#include <Eigen/Core>

#include "core/bo/box_minimiser.h"
#include "core/bo/marginal_likelihood.h"
#include "core/bo/matern52_kernel.h"
#include "core/common/random.h"
#include "core/common/status.h"

namespace btrl::bo {

// Bounds and effort of the marginal-likelihood fit. Length scales are in unit-box input units, the
// variances in standardised output units (so the defaults suit any objective's scale).
struct GpFitOptions {
  double min_length_scale = 1e-2;
  double max_length_scale = 1e1;
  double min_signal_variance = 5e-2;
  double max_signal_variance = 2e1;
  // Must be > 0 (the fit works in log-space). 1e-6 suits deterministic objectives such as a seeded
  // BT rollout while keeping duplicate points factorisable without jitter.
  double min_noise_variance = 1e-6;
  double max_noise_variance = 1.0;
  // Gamma(shape, rate) prior on each length scale, making the fit a maximum a posteriori (penalised
  // marginal likelihood); shape 0 = none (pure maximum likelihood). Default Gamma(3, 6) (mode 1/3 of
  // the box, GPyTorch/BoTorch's classic choice): with pure ML, points clustered around a local
  // optimum drive some length scales to the upper bound (the dimension is then ignored) and more
  // 6-D Hartmann runs stall (bo_bench seeds 1-6: 3 of 6 runs stall at a local optimum under ML, one
  // of them 5.6% below the optimum; 2 of 6 stall at 3.6% with the prior).
  LengthScalePrior length_scale_prior = {.shape = 3.0, .rate = 6.0};
  // Candidate starts: the warm start, when one is given, the fixed default (every length scale 0.3,
  // s2 = 1, noise 1e-3, clamped to the bounds) and this many uniform draws in the log-space box.
  int random_restarts = 8;
  // The candidates are screened by their likelihood (no gradient: about a quarter of the cost of an
  // optimiser step) and the local optimiser runs from this many of the best (ties: earlier first).
  int local_starts = 2;
  // The local optimiser run from every selected start.
  BoxMinimiserOptions minimiser = {.max_iterations = 60, .relative_tolerance = 1e-9};
};

// OK when every bound is positive and finite with min <= max, random_restarts >= 0,
// local_starts >= 1 and the prior's shape and rate are finite and >= 0; otherwise names the field.
Status ValidateGpFitOptions(const GpFitOptions& options);

// Counters since construction (never reset by SetData/Fit).
struct GpStats {
  int fits = 0;                    // Fit() calls that succeeded
  int likelihood_evaluations = 0;  // marginal-likelihood (+ gradient) evaluations inside Fit()
  int likelihood_jitter_events = 0;  // ... of which needed a jitter to factorise
  int factorisations = 0;          // full Cholesky factorisations of the training covariance
                                   // (each jitter retry counts)
  int appends = 0;                 // rank-one extensions of the factor by Append()
  int append_refactorisations = 0; // Append() calls whose new pivot was too small: refactorised
  int jitter_events = 0;           // factorisations that needed a jitter
  double max_jitter = 0.0;         // the largest jitter ever used (standardised output units)
};

struct GpPosterior {
  double mean = 0.0;      // output units
  double variance = 0.0;  // output units squared, >= 0
};

class GaussianProcess {
 public:
  explicit GaussianProcess(int dim);

  int dim() const { return dim_; }
  int size() const { return n_; }
  const Eigen::MatrixXd& inputs() const { return X_; }    // dim x size()
  const Eigen::VectorXd& outputs() const { return y_; }   // size(), caller's units
  const GpHyperparameters& hyperparameters() const { return hp_; }
  double output_mean() const { return y_mean_; }
  double output_scale() const { return y_scale_; }
  // The jitter currently on the diagonal (0 when none was needed), standardised output units.
  double jitter() const { return jitter_; }
  const GpStats& stats() const { return stats_; }

  // Replaces the data (X: dim x n, n >= 1; y: n) and uses the given hyper-parameters.
  Status SetData(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const GpHyperparameters& hp);

  // Replaces the data and fits the hyper-parameters: multi-start maximisation of the log marginal
  // likelihood (screened starts, then local optimisation from the best; see GpFitOptions).
  // `warm_start`, when not null, is the first candidate (e.g. the previous fit). Random starts come
  // from `rng` (advanced).
  Status Fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const GpFitOptions& options,
             Rng& rng, const GpHyperparameters* warm_start = nullptr);

  // Adds one observation with the current hyper-parameters and standardisation, in O(n^2).
  // Needs size() >= 1 (SetData or Fit first), else FailedPrecondition.
  Status Append(const Eigen::VectorXd& x, double y);

  // Log marginal likelihood of the standardised outputs under the current hyper-parameters (without
  // the length-scale prior).
  double LogMarginalLikelihood() const;

  // Posterior at one point (dim values). Needs size() >= 1 (dies otherwise: a bug).
  GpPosterior Predict(const Eigen::VectorXd& x) const;

  // Posterior means and variances at the columns of Q (dim x m), using matrix operations.
  void PredictBatch(const Eigen::MatrixXd& Q, Eigen::VectorXd* mean, Eigen::VectorXd* variance) const;

  // Posterior at x and the gradients of mean and variance with respect to x.
  GpPosterior PredictWithGradient(const Eigen::VectorXd& x, Eigen::VectorXd* d_mean,
                                  Eigen::VectorXd* d_variance) const;

 private:
  Status ValidateData(const Eigen::MatrixXd& X, const Eigen::VectorXd& y) const;
  Status ValidateHyperparameters(const GpHyperparameters& hp) const;
  // Factorises K(X) + (noise + jitter) I for the given hyper-parameters into the members, adding
  // jitter only if needed. On failure nothing changes.
  Status Factorise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y_std, const GpHyperparameters& hp);
  const auto Lower() const { return L_.topLeftCorner(n_, n_).triangularView<Eigen::Lower>(); }

  int dim_;
  int n_ = 0;
  Eigen::MatrixXd X_;         // dim x n
  Eigen::VectorXd y_;         // caller's units
  Eigen::VectorXd y_std_;     // standardised
  double y_mean_ = 0.0;
  double y_scale_ = 1.0;
  GpHyperparameters hp_;
  double jitter_ = 0.0;
  Eigen::MatrixXd L_;         // lower Cholesky factor in the top-left n x n corner (capacity >= n)
  Eigen::VectorXd alpha_;     // (K + (noise + jitter) I)^-1 y_std
  GpStats stats_;
};

}  // namespace btrl::bo
