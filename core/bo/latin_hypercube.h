// LatinHypercube: a seeded Latin hypercube design in the unit box [0, 1]^dim, the initial points of
// Bayesian optimisation before a Gaussian process is fitted.
//
// Each dimension is cut into n equal strata and every stratum holds exactly one point; the strata are
// matched across dimensions by independent random permutations and each point sits uniformly at
// random inside its cell. The draws come only from `rng`, so the same stream gives the same design.
//
// Thread safety: a free function; `rng` is the caller's and is advanced.
#pragma once

#include <Eigen/Core>

#include "core/common/random.h"

namespace btrl::bo {

// Returns a dim x n matrix, one point per column, every coordinate in [0, 1).
// n >= 0 and dim >= 1, else a bug (dies).
Eigen::MatrixXd LatinHypercube(int n, int dim, Rng& rng);

}  // namespace btrl::bo
