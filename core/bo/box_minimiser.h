// MinimiseInBox: a projected limited-memory BFGS minimiser of a smooth function on a box
// lo <= x <= hi, the local optimiser behind BT-BO's hyper-parameter fit and acquisition search.
//
// Method: at each iterate the variables at a bound whose gradient points outward are held fixed;
// an L-BFGS direction over the free variables is searched with backtracking along the projected path
// P(x + a d) under an Armijo condition; the curvature pair is kept only when s.y > 0. A non-finite
// objective value is treated as "too far" (the step is shortened), so objectives may return +inf
// outside their domain. Deterministic: no random draws, no threads.
//
// Thread safety: a free function; the objective is called on the caller's thread.
#pragma once

#include <functional>

#include <Eigen/Core>

namespace btrl::bo {

struct BoxMinimiserOptions {
  // Maximum number of accepted steps (iterations).
  int max_iterations = 100;
  // Number of curvature pairs kept.
  int memory = 7;
  // Stop when the infinity norm of the projected gradient falls below this.
  double gradient_tolerance = 1e-7;
  // Stop when an accepted step lowers f by less than this times max(1, |f|).
  double relative_tolerance = 1e-10;
  // Backtracking halvings per line search before giving up.
  int max_line_search_steps = 30;
  // The first step moves at most this fraction of the box's largest side.
  double initial_step_fraction = 0.1;
};

struct BoxMinimum {
  Eigen::VectorXd x;      // the best point found (inside the box)
  double value = 0.0;     // f(x)
  int iterations = 0;     // accepted steps
  int evaluations = 0;    // objective calls
  bool converged = false; // a tolerance was met (false: iteration limit or failed line search)
};

// f(x, grad): returns f at x and, when grad is not null, writes its gradient (same size as x).
using BoxObjective = std::function<double(const Eigen::VectorXd& x, Eigen::VectorXd* grad)>;

// Minimises f from x0 (projected into the box first). lo <= hi componentwise, all of the same size,
// else a bug (dies). If f(x0) is not finite the start is returned unchanged with converged = false.
BoxMinimum MinimiseInBox(const BoxObjective& f, const Eigen::VectorXd& x0, const Eigen::VectorXd& lo,
                         const Eigen::VectorXd& hi, const BoxMinimiserOptions& options = {});

}  // namespace btrl::bo
