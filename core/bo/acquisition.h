// MaximiseExpectedImprovement: the acquisition step of BT-BO: the point of the unit box with the
// largest expected improvement over the incumbent under a fitted GaussianProcess.
//
// Method (multi-start local search inside the bounds): log EI is evaluated in one batch at
// `random_candidates` uniform points and `local_candidates` Gaussian perturbations of the best
// observed points (several scales, clipped to the box); the `local_starts` best candidates and the
// incumbent's neighbourhood seed a projected L-BFGS ascent of log EI (analytic gradient through the
// GP posterior); the best end point wins. log EI (not EI) is optimised so that starts far from the
// incumbent still see a gradient. Every draw comes from `rng`, so the result is a function of the
// GP, the options and the stream.
//
// Thread safety: reads the GP only; `rng` is the caller's and is advanced.
#pragma once

#include <Eigen/Core>

#include "core/bo/box_minimiser.h"
#include "core/bo/gaussian_process.h"
#include "core/common/random.h"

namespace btrl::bo {

struct AcquisitionOptions {
  // EI margin in standardised output units (multiplied by the GP's output scale): improvement counts
  // only beyond best + xi * scale. 0 = plain EI; larger values explore more.
  double xi = 0.0;
  // Uniform candidates in the unit box, screened in one batch. (512 and 50 local iterations gave the
  // same 6-D Hartmann results on bo_bench seeds 1-6 for ~25% more time.)
  int random_candidates = 256;
  // Perturbations of the best observed points (standard deviations 0.005, 0.03, 0.15 in turn).
  int local_candidates = 128;
  // How many of the best observed points the perturbations are centred on.
  int anchors = 5;
  // Candidates refined by the local optimiser (the best by log EI, plus the best local candidate).
  int local_starts = 5;
  // The local optimiser.
  BoxMinimiserOptions minimiser = {.max_iterations = 30, .relative_tolerance = 1e-10};
};

struct AcquisitionResult {
  Eigen::VectorXd x;     // in the unit box
  double log_ei = 0.0;   // log EI at x (output units)
  int evaluations = 0;   // posterior evaluations used (batch + local)
};

// `best` is the incumbent (largest observed output). The GP must hold at least one point (else a
// bug, dies); options must be non-negative counts with random_candidates + local_candidates >= 1.
AcquisitionResult MaximiseExpectedImprovement(const GaussianProcess& gp, double best,
                                              const AcquisitionOptions& options, Rng& rng);

// log EI at a unit-box point and, when grad is not null, its gradient; what the optimiser climbs.
// `xi_raw` is in output units.
double LogExpectedImprovementAt(const GaussianProcess& gp, const Eigen::VectorXd& x, double best,
                                double xi_raw, Eigen::VectorXd* grad);

}  // namespace btrl::bo
