// BayesianOptimiser: BT-BO (SPEC.md §3), Gaussian-process Bayesian optimisation that maximises a
// black-box objective f(theta) -> double over a box (btrl maximises a BT's episode return over its
// learnable parameters, one optimiser per context).
//
// Method: the first `initial_points` suggestions are a seeded Latin hypercube over the box; after
// that a GaussianProcess (Matérn 5/2 ARD, inputs normalised to the unit box, outputs standardised,
// hyper-parameters by maximum marginal likelihood) models f and the next suggestion maximises the
// expected improvement over the best observed value. Hyper-parameters are refitted at every
// observation up to `refit_every_until` observations and then whenever the data grew by
// `refit_growth`; in between, each observation extends the Cholesky factor incrementally.
//
// Interface: ask/tell (`Suggest()` / `Observe(x, y)`), or `Maximise(f, budget)` which loops them.
// Observations need not come from Suggest() (any point inside the box may be told).
//
// Determinism and checkpointing: every random draw comes from a child stream of the `Rng` given at
// creation, derived from the number of observations (Rng::Derive({"bo-acquisition", n}), ...); the
// model after n observations is a function of the observation sequence alone. Hence Suggest() is
// idempotent (calling it twice without Observe returns the same point), the same seed and the same
// observations give bit-identical suggestions, and a run resumes exactly from a BoCheckpoint (the
// observations plus the stream): Restore() replays the model updates, including hyper-parameter
// refits, on the first Suggest().
//
// Errors: bad options or bounds fail Create(); a point of the wrong size, not finite or outside the
// box, or a NaN/inf objective value fails Observe() with InvalidArgument naming the evaluation
// (1-based) and changes nothing; Maximise() stops at the first bad evaluation and returns its error.
//
// Thread safety: not thread-safe (one optimiser per context, one thread); the objective is called on
// the caller's thread.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/bo/acquisition.h"
#include "core/bo/gaussian_process.h"
#include "core/common/random.h"
#include "core/common/status.h"

namespace btrl::bo {

// One optimised dimension: a name for messages (e.g. "1.dx"; empty: "x[i]") and finite bounds lo < hi.
struct BoDimension {
  std::string name;
  double lo = 0.0;
  double hi = 1.0;
};

struct BoOptions {
  // Latin-hypercube points before the first GP (>= 2).
  int initial_points = 10;
  // Evaluations per context used by Maximise(f) (SPEC.md §3: 200).
  int budget = 200;
  // Refit hyper-parameters at every observation while there are at most this many observations ...
  int refit_every_until = 40;
  // ... and later whenever the number of observations grew by this fraction since the last refit
  // (0.1: at 44, 49, 54, ...). In between, observations are appended to the Cholesky factor.
  double refit_growth = 0.1;
  // Hyper-parameter bounds and multi-start effort (unit-box inputs, standardised outputs).
  GpFitOptions gp;
  // Expected-improvement maximisation.
  AcquisitionOptions acquisition;
};

// Everything needed to resume a run bit-identically, given the same dimensions and options.
// Persisted by callers (storage's checkpoint layout); bump kVersion when a field changes meaning.
struct BoCheckpoint {
  static constexpr int kVersion = 1;
  int version = kVersion;
  uint64_t rng_seed = 0;     // Rng::seed() of the stream given to Create()
  Rng::State rng_state{};    // Rng::Save() of that stream
  std::vector<std::vector<double>> xs;  // observed points, in the caller's units, in order
  std::vector<double> ys;               // their objective values
};

struct BoStats {
  int evaluations = 0;                  // observations so far
  GpStats gp;                           // fits, factorisations, appends, jitter events
  int acquisition_evaluations = 0;      // GP posterior evaluations spent maximising EI
  double fit_seconds = 0.0;             // wall time in model updates (fits and appends)
  double acquisition_seconds = 0.0;     // wall time maximising EI
  // The current model (when one exists): hyper-parameters (unit-box / standardised units), log
  // marginal likelihood and the jitter on its diagonal.
  std::optional<GpHyperparameters> hyperparameters;
  double log_marginal_likelihood = 0.0;
  double jitter = 0.0;
};

struct BoResult {
  std::vector<double> best_x;  // the best observed point (caller's units)
  double best_y = 0.0;         // its value
  int best_evaluation = 0;     // its 1-based evaluation number (first one on ties)
  std::vector<double> ys;      // every observed value, in order (ys.size() = evaluations)
};

class BayesianOptimiser {
 public:
  using Point = std::vector<double>;
  using Objective = std::function<double(const Point&)>;

  // Validates dimensions (>= 1, finite, lo < hi) and options. `rng` seeds every draw.
  static StatusOr<BayesianOptimiser> Create(std::vector<BoDimension> dims, const BoOptions& options,
                                            const Rng& rng);
  // Create() then re-observes the checkpoint's points; fails on a version or dimension mismatch or
  // a bad observation (naming it).
  static StatusOr<BayesianOptimiser> Restore(std::vector<BoDimension> dims, const BoOptions& options,
                                             const BoCheckpoint& checkpoint);

  // The next point to evaluate (caller's units, inside the box).
  StatusOr<Point> Suggest();
  // Records f(x) = y.
  Status Observe(const Point& x, double y);
  // Suggest/evaluate/Observe until `budget` observations exist in total (counting earlier ones, so a
  // restored run continues to the same budget); returns the best observation.
  StatusOr<BoResult> Maximise(const Objective& f, int budget);
  StatusOr<BoResult> Maximise(const Objective& f) { return Maximise(f, options_.budget); }

  int num_observations() const { return static_cast<int>(ys_.size()); }
  const std::vector<BoDimension>& dims() const { return dims_; }
  const BoOptions& options() const { return options_; }
  // The best observation so far; FailedPrecondition before the first one.
  StatusOr<BoResult> Best() const;
  BoCheckpoint Checkpoint() const;
  BoStats stats() const;
  // The surrogate after the last Suggest() (null before the first GP); inputs in the unit box.
  const GaussianProcess* model() const { return model_ ? &*model_ : nullptr; }

 private:
  BayesianOptimiser(std::vector<BoDimension> dims, const BoOptions& options, const Rng& rng);
  Status ValidatePoint(const Point& x, int evaluation) const;
  Eigen::VectorXd ToUnit(const Point& x) const;
  Point FromUnit(const Eigen::VectorXd& u) const;
  bool RefitDue(int n) const;
  // Brings the model up to the current observations, one observation at a time.
  Status SyncModel();

  std::vector<BoDimension> dims_;
  BoOptions options_;
  Rng rng_;
  Eigen::MatrixXd design_;        // dim x initial_points, unit box
  std::vector<Point> xs_;
  Eigen::MatrixXd unit_xs_;       // dim x capacity; first num_observations() columns used
  std::vector<double> ys_;
  std::optional<GaussianProcess> model_;
  int model_n_ = 0;               // observations the model includes
  int last_fit_n_ = 0;
  BoStats stats_;
};

}  // namespace btrl::bo
