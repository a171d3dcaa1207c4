#include "core/bo/bayesian_optimiser.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <utility>

#include "core/bo/latin_hypercube.h"
#include "core/common/logging.h"

namespace btrl::bo {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%g", v);
  return buf;
}

std::string FormatPoint(const std::vector<double>& x) {
  std::string s = "[";
  for (size_t i = 0; i < x.size(); ++i) s += (i ? ", " : "") + Num(x[i]);
  return s + "]";
}

std::string DimName(const BoDimension& d, size_t i) {
  return d.name.empty() ? "x[" + std::to_string(i) + "]" : d.name;
}

}  // namespace

BayesianOptimiser::BayesianOptimiser(std::vector<BoDimension> dims, const BoOptions& options,
                                     const Rng& rng)
    : dims_(std::move(dims)), options_(options), rng_(rng) {
  Rng design_rng = rng_.Derive({"bo-design"});
  design_ = LatinHypercube(options_.initial_points, static_cast<int>(dims_.size()), design_rng);
  unit_xs_.resize(static_cast<Eigen::Index>(dims_.size()), 0);
}

StatusOr<BayesianOptimiser> BayesianOptimiser::Create(std::vector<BoDimension> dims,
                                                      const BoOptions& options, const Rng& rng) {
  if (dims.empty()) return InvalidArgumentError("BO needs at least one dimension");
  for (size_t i = 0; i < dims.size(); ++i) {
    const BoDimension& d = dims[i];
    if (!std::isfinite(d.lo) || !std::isfinite(d.hi) || !(d.lo < d.hi)) {
      return InvalidArgumentError("dimension " + DimName(d, i) + ": bounds [" + Num(d.lo) + ", " +
                                  Num(d.hi) + "] must be finite with lo < hi");
    }
  }
  if (options.initial_points < 2) {
    return InvalidArgumentError("BoOptions.initial_points = " + std::to_string(options.initial_points) +
                                ", expected >= 2");
  }
  if (options.budget < 1) {
    return InvalidArgumentError("BoOptions.budget = " + std::to_string(options.budget) + ", expected >= 1");
  }
  if (options.refit_every_until < 0 || !(options.refit_growth >= 0) || !std::isfinite(options.refit_growth)) {
    return InvalidArgumentError("BoOptions: refit_every_until and refit_growth must be >= 0");
  }
  const AcquisitionOptions& a = options.acquisition;
  if (a.random_candidates < 0 || a.local_candidates < 0 || a.random_candidates + a.local_candidates < 1 ||
      a.anchors < 0 || a.local_starts < 0 || !(a.xi >= 0)) {
    return InvalidArgumentError(
        "BoOptions.acquisition: counts must be >= 0 with at least one candidate, and xi >= 0");
  }
  BTRL_RETURN_IF_ERROR(ValidateGpFitOptions(options.gp).WithContext("BoOptions.gp"));
  return BayesianOptimiser(std::move(dims), options, rng);
}

StatusOr<BayesianOptimiser> BayesianOptimiser::Restore(std::vector<BoDimension> dims,
                                                       const BoOptions& options,
                                                       const BoCheckpoint& checkpoint) {
  if (checkpoint.version != BoCheckpoint::kVersion) {
    return InvalidArgumentError("BO checkpoint version " + std::to_string(checkpoint.version) +
                                ", this build reads version " + std::to_string(BoCheckpoint::kVersion));
  }
  if (checkpoint.xs.size() != checkpoint.ys.size()) {
    return InvalidArgumentError("BO checkpoint has " + std::to_string(checkpoint.xs.size()) +
                                " points but " + std::to_string(checkpoint.ys.size()) + " values");
  }
  Rng rng;
  rng.Restore(checkpoint.rng_seed, checkpoint.rng_state);
  BTRL_ASSIGN_OR_RETURN(BayesianOptimiser bo, Create(std::move(dims), options, rng));
  for (size_t i = 0; i < checkpoint.xs.size(); ++i) {
    BTRL_RETURN_IF_ERROR(bo.Observe(checkpoint.xs[i], checkpoint.ys[i]).WithContext("BO checkpoint"));
  }
  return bo;
}

Status BayesianOptimiser::ValidatePoint(const Point& x, int evaluation) const {
  const std::string where = "evaluation " + std::to_string(evaluation);
  if (x.size() != dims_.size()) {
    return InvalidArgumentError(where + ": point has " + std::to_string(x.size()) + " values, expected " +
                                std::to_string(dims_.size()));
  }
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || x[i] < dims_[i].lo || x[i] > dims_[i].hi) {
      return InvalidArgumentError(where + ": " + DimName(dims_[i], i) + " = " + Num(x[i]) +
                                  " is outside [" + Num(dims_[i].lo) + ", " + Num(dims_[i].hi) + "]");
    }
  }
  return Status::Ok();
}

Eigen::VectorXd BayesianOptimiser::ToUnit(const Point& x) const {
  Eigen::VectorXd u(static_cast<Eigen::Index>(x.size()));
  for (size_t i = 0; i < x.size(); ++i) u(i) = (x[i] - dims_[i].lo) / (dims_[i].hi - dims_[i].lo);
  return u;
}

BayesianOptimiser::Point BayesianOptimiser::FromUnit(const Eigen::VectorXd& u) const {
  Point x(dims_.size());
  for (size_t i = 0; i < x.size(); ++i) {
    // Clamped: lo + u (hi - lo) can round past hi.
    x[i] = std::clamp(dims_[i].lo + u(i) * (dims_[i].hi - dims_[i].lo), dims_[i].lo, dims_[i].hi);
  }
  return x;
}

Status BayesianOptimiser::Observe(const Point& x, double y) {
  const int evaluation = num_observations() + 1;
  BTRL_RETURN_IF_ERROR(ValidatePoint(x, evaluation));
  if (!std::isfinite(y)) {
    return InvalidArgumentError("evaluation " + std::to_string(evaluation) + " at " + FormatPoint(x) +
                                ": objective value " + Num(y) + " is not finite");
  }
  const Eigen::Index n = num_observations();
  if (unit_xs_.cols() <= n) unit_xs_.conservativeResize(Eigen::NoChange, std::max<Eigen::Index>(16, 2 * n));
  unit_xs_.col(n) = ToUnit(x);
  xs_.push_back(x);
  ys_.push_back(y);
  ++stats_.evaluations;
  return Status::Ok();
}

bool BayesianOptimiser::RefitDue(int n) const {
  if (!model_ || n <= options_.refit_every_until) return true;
  const int step = std::max(1, static_cast<int>(std::ceil(options_.refit_growth * last_fit_n_)));
  return n >= last_fit_n_ + step;
}

Status BayesianOptimiser::SyncModel() {
  const auto t0 = std::chrono::steady_clock::now();
  const int total = num_observations();
  if (model_n_ < options_.initial_points - 1) model_n_ = std::min(total, options_.initial_points - 1);
  while (model_n_ < total) {
    const int n = model_n_ + 1;
    if (RefitDue(n)) {
      Rng fit_rng = rng_.Derive({"bo-gp-fit", n});
      const Eigen::Map<const Eigen::VectorXd> y(ys_.data(), n);
      GaussianProcess gp = model_ ? *model_ : GaussianProcess(static_cast<int>(dims_.size()));
      const GpHyperparameters* warm = model_ ? &model_->hyperparameters() : nullptr;
      BTRL_RETURN_IF_ERROR(
          gp.Fit(unit_xs_.leftCols(n), y, options_.gp, fit_rng, warm)
              .WithContext("fitting the GP to " + std::to_string(n) + " observations"));
      model_ = std::move(gp);
      last_fit_n_ = n;
    } else {
      BTRL_RETURN_IF_ERROR(model_->Append(unit_xs_.col(n - 1), ys_[n - 1])
                               .WithContext("adding observation " + std::to_string(n) + " to the GP"));
    }
    model_n_ = n;
  }
  stats_.fit_seconds += SecondsSince(t0);
  return Status::Ok();
}

StatusOr<BayesianOptimiser::Point> BayesianOptimiser::Suggest() {
  const int n = num_observations();
  if (n < options_.initial_points) return FromUnit(design_.col(n));
  BTRL_RETURN_IF_ERROR(SyncModel());
  const auto t0 = std::chrono::steady_clock::now();
  Rng acq_rng = rng_.Derive({"bo-acquisition", n});
  const double best = *std::max_element(ys_.begin(), ys_.end());
  const AcquisitionResult r = MaximiseExpectedImprovement(*model_, best, options_.acquisition, acq_rng);
  stats_.acquisition_evaluations += r.evaluations;
  stats_.acquisition_seconds += SecondsSince(t0);
  return FromUnit(r.x);
}

StatusOr<BoResult> BayesianOptimiser::Maximise(const Objective& f, int budget) {
  if (budget < 1) return InvalidArgumentError("Maximise budget " + std::to_string(budget) + " < 1");
  while (num_observations() < budget) {
    BTRL_ASSIGN_OR_RETURN(Point x, Suggest());
    const double y = f(x);
    BTRL_RETURN_IF_ERROR(Observe(x, y));
  }
  return Best();
}

StatusOr<BoResult> BayesianOptimiser::Best() const {
  if (ys_.empty()) return FailedPreconditionError("no observations yet");
  BoResult r;
  const auto it = std::max_element(ys_.begin(), ys_.end());  // first maximum
  const size_t i = static_cast<size_t>(it - ys_.begin());
  r.best_x = xs_[i];
  r.best_y = *it;
  r.best_evaluation = static_cast<int>(i) + 1;
  r.ys = ys_;
  return r;
}

BoCheckpoint BayesianOptimiser::Checkpoint() const {
  BoCheckpoint c;
  c.rng_seed = rng_.seed();
  c.rng_state = rng_.Save();
  c.xs = xs_;
  c.ys = ys_;
  return c;
}

BoStats BayesianOptimiser::stats() const {
  BoStats s = stats_;
  if (model_) {
    s.gp = model_->stats();
    s.hyperparameters = model_->hyperparameters();
    s.log_marginal_likelihood = model_->LogMarginalLikelihood();
    s.jitter = model_->jitter();
  }
  return s;
}

}  // namespace btrl::bo
